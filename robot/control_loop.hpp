#pragma once
// The 1 kHz cycle of tandem-rt (DESIGN.md): wait (absolute deadline) ->
// receive -> dynamics -> control -> limits -> send -> telemetry push + gains
// poll, every phase timed into the shared histograms. Everything it touches
// is built before the RT thread starts; run() is the RT thread's body.
#include <atomic>
#include <cstdint>
#include <string>

#include "ipc/shm_layout.hpp"
#include "robot/robot_io.hpp"
#include "rt/guard.hpp"
#include "rt/periodic_clock.hpp"
#include "rt/syscall_monitor.hpp"
#include "rt/thread_usage.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::robot {

/// How the loop ended.
enum class LoopEnd : std::uint32_t { kRunning, kStopped, kFault };

/// How the safe stop ended (ControlLoop::safe_end()).
enum class SafeEnd : std::uint8_t {
  kNone,          ///< not ended (the loop runs, or has not stopped yet)
  kConfirmed,     ///< every drive's statusword said disabled
  kNodesStopped,  ///< not confirmed within kSafeConfirmTimeout_ns: NMT stop sent to every node
};

/// What paces the cycles. kRealTime: the absolute-deadline periodic clock.
/// kPlant (simulation only, tandem-rt --clock plant): the plant is the time
/// master: each cycle starts as soon as the feedback to the last SYNC has
/// arrived (the lock-step plant answers after its step), so a run is
/// deterministic and as fast as the plant and the controllers allow. The
/// cycle's code is the same; only the wait differs.
enum class ClockSource : std::uint8_t { kRealTime, kPlant };

class ControlLoop {
 public:
  ControlLoop(const vehicle::VehicleConfig& vehicle, Bus& bus, Controller& controller,
              shm::TelemetryRegion& telemetry, const shm::GainsRegion& gains,
              rt::ShmRegion& heartbeat) noexcept;
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  /// RT thread body: runs until request_stop() or a fault, then drives to
  /// the safe state (see kSafeCycles) before returning. RT-safe.
  void run() noexcept;
  static void run_thunk(void* self) noexcept { static_cast<ControlLoop*>(self)->run(); }

  // run() in its three parts, for a caller that paces the cycles itself
  // (bench-control): begin() once on the thread that will cycle, cycle()
  // per period (false: the safe-state cycles are done), finish() once.
  void begin() noexcept;
  [[nodiscard]] bool cycle(const rt::Tick& tick) noexcept;
  void finish() noexcept;
  /// The last cycle's phase durations (wall ns, rt::Phase order).
  [[nodiscard]] const std::array<std::int32_t, rt::kPhaseCount>& last_phase_ns() const noexcept {
    return phase_ns_;
  }
  /// Fault bits latched so far (shm::FaultBit).
  [[nodiscard]] std::uint32_t faults() const noexcept { return faults_; }
  /// Mailbox gain versions the RT thread refused (gains::first_out_of_range);
  /// the running gains stay. Any thread.
  [[nodiscard]] std::uint64_t gains_refused() const noexcept {
    return gains_refused_.load(std::memory_order_relaxed);
  }

  /// Any thread (signal handling in main). The loop drives to the safe state and ends.
  void request_stop() noexcept { stop_.store(true, std::memory_order_release); }
  [[nodiscard]] LoopEnd end() const noexcept { return end_.load(std::memory_order_acquire); }
  [[nodiscard]] bool finished() const noexcept { return end() != LoopEnd::kRunning; }

  /// Counts in the RT section since the first cycle (valid once finished()).
  [[nodiscard]] rt::GuardCounts rt_counts() const noexcept { return counts_; }
  /// Page faults and context switches of the RT section (valid once finished()).
  [[nodiscard]] rt::ThreadUsage rt_usage() const noexcept { return usage_; }
  [[nodiscard]] const rt::PeriodicClock& clock() const noexcept { return clock_; }

  /// --check-rt: count the RT section's system calls with `monitor` (its
  /// supervisor already started). Set before the thread starts.
  void set_syscall_monitor(rt::SyscallMonitor* monitor) noexcept { monitor_ = monitor; }
  /// Set before the thread starts.
  void set_clock_source(ClockSource c) noexcept { clock_source_ = c; }
  /// Stop (safe state, LoopEnd::kStopped) in the cycle the controller's task
  /// is done: every vehicle of a team on the plant clock stops in the same
  /// cycle, not when a main thread polling at 20 Hz notices. Before the thread starts.
  void set_stop_when_done(bool on) noexcept { stop_when_done_ = on; }
  [[nodiscard]] ClockSource clock_source() const noexcept { return clock_source_; }
  /// Real-time clock only: RobotState::clock_s is CLOCK_REALTIME (s since
  /// the epoch) at each cycle's deadline instead of the time since the first
  /// cycle: the team clock, common to vehicles whose clocks are synchronized
  /// (PTP, chrony), on which a team task's start is given. The offset to
  /// CLOCK_MONOTONIC is read once in begin(): a clock step during the run
  /// does not move the trajectory, slewing moves both clocks alike. The
  /// deadlines are then on that clock's period grid
  /// (PeriodicClock::start_aligned), so a team's cycles are in phase.
  /// Before the thread starts.
  void set_epoch_clock(bool on) noexcept { epoch_clock_ = on; }

  /// Plant clock: the first feedback may wait for the other vehicles of a
  /// team to come up; later ones for a plant step; a partial feedback for
  /// the rest of it (then the missing nodes count as missed).
  static constexpr std::int64_t kPlantFirstTimeout_ns = 30'000'000'000;
  static constexpr std::int64_t kPlantTimeout_ns = 500'000'000;
  static constexpr std::int64_t kPlantGrace_ns = 20'000'000;
  /// System calls outside the allowlist in the RT section (valid once
  /// finished()); -1 when not counted (no monitor, or the kernel refused:
  /// syscall_monitor_error() says why).
  [[nodiscard]] std::int64_t rt_syscalls() const noexcept { return syscalls_; }
  [[nodiscard]] const std::string& syscall_monitor_error() const noexcept { return monitor_error_; }

  /// The safe stop (docs/safety.md): with safe_state = "joint_damping" the
  /// drives first damp the motion, until every joint is slower than
  /// kDampedSpeed or for kDampingMax_ns; then zero torque, brakes and
  /// disable, for at least kSafeCycles cycles and until every drive's
  /// statusword (a QDD drive: its own state) says disabled (Bus::drives_disabled()), or for
  /// kSafeConfirmTimeout_ns, after which every node gets an NMT stop
  /// (Bus::stop_nodes()) and kNmtStopCycles more cycles
  /// (SafeEnd::kNodesStopped): the drives' abort-connection reaction
  /// (0x6007) then disables them.
  static constexpr int kSafeCycles = 20;
  static constexpr int kNmtStopCycles = 10;
  static constexpr std::int64_t kSafeConfirmTimeout_ns = 200'000'000;
  static constexpr std::int64_t kDampingMax_ns = 1'000'000'000;
  static constexpr double kDampedSpeed = 0.05;  ///< rad/s (base: m/s)
  [[nodiscard]] SafeEnd safe_end() const noexcept { return safe_end_.load(std::memory_order_acquire); }
  /// Cycles from the safe stop's start to its end (valid once finished()).
  [[nodiscard]] std::uint64_t safe_stop_cycles() const noexcept { return safe_stop_cycles_; }

 private:
  /// The safe state's command: damping while that phase lasts, else brakes.
  [[nodiscard]] Command safe_command(const RobotState& s) noexcept;
  /// After the safe state's write: true while it must go on.
  [[nodiscard]] bool continue_safe_stop(const Command& sent) noexcept;
  /// Every joint's torque finite (NaN, inf: false).
  [[nodiscard]] bool finite(const Command& cmd) const noexcept;
  void clamp(Command& cmd) const noexcept;
  void publish(const RobotState& s, const Command& cmd, const rt::Tick& tick,
               const std::array<std::int32_t, rt::kPhaseCount>& phase_ns) noexcept;
  void poll_gains() noexcept;
  void run_plant_clock() noexcept;

  const vehicle::VehicleConfig& vehicle_;
  Bus& bus_;
  Controller& controller_;
  shm::TelemetryRegion& telemetry_;
  const shm::GainsRegion& gains_box_;
  rt::ShmRegion& heartbeat_;
  rt::PeriodicClock clock_;
  double dt_s_;                           ///< the period, s
  gains::GainValues gains_;               ///< running (what the controller has)
  gains::GainValues gains_target_;        ///< the adopted mailbox set, gains_ slews to it
  std::uint64_t gains_version_ = 0;       ///< adopted
  std::uint64_t gains_seen_version_ = 0;  ///< adopted or refused
  std::atomic<std::uint64_t> gains_refused_{0};
  std::uint32_t faults_ = 0;
  rt::GuardCounts base_{};
  rt::GuardCounts counts_{};
  rt::ThreadUsage usage_{};
  rt::SyscallMonitor* monitor_ = nullptr;
  std::string monitor_error_;
  std::int64_t syscalls_ = -1;
  RobotState state_;
  Command cmd_;
  std::array<std::int32_t, rt::kPhaseCount> phase_ns_{};
  std::uint64_t max_consecutive_ = 0;
  bool damping_ = false;  ///< the joint-damping phase of the safe stop
  std::int64_t damping_cycles_ = 0;
  std::int64_t damping_max_cycles_;
  std::int64_t brake_cycles_ = 0;  ///< cycles of the disabling command sent
  std::int64_t confirm_timeout_cycles_;
  int nmt_stop_left_ = 0;  ///< cycles still to run after the NMT stop
  std::uint64_t safe_start_cycle_ = 0;
  std::uint64_t safe_stop_cycles_ = 0;
  std::atomic<SafeEnd> safe_end_{SafeEnd::kNone};
  ClockSource clock_source_ = ClockSource::kRealTime;
  bool stop_when_done_ = false;
  bool epoch_clock_ = false;
  std::int64_t epoch_offset_ns_ = 0;  ///< CLOCK_REALTIME − CLOCK_MONOTONIC at begin()
  std::int64_t first_deadline_ns_ = -1;
  bool safe_ = false;
  LoopEnd why_ = LoopEnd::kStopped;
  bool counting_syscalls_ = false;
  rt::ThreadUsage usage_start_{};
  std::uint64_t syscalls_start_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<LoopEnd> end_{LoopEnd::kRunning};
};

}  // namespace tandem::robot
