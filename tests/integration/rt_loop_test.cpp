// The real control loop of tandem-rt, in process, with the allocation/lock
// guards linked: the real loop counts 0, a deliberately allocating
// controller is caught, overruns raise the fault, gains arrive through the
// mailbox, and every stop goes through the safe state.
#include "robot/control_loop.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "rt/rt_thread.hpp"
#include "tests/rt/host_noise.hpp"

namespace tandem {
namespace {

vehicle::VehicleConfig test_vehicle(int overrun_limit) {
  vehicle::VehicleConfig v;
  v.name = "loop_test_" + std::to_string(::getpid());
  v.rt.period_ns = 1'000'000;
  v.rt.overrun_limit = overrun_limit;
  v.n_joints = 9;
  v.limits.tau_max.assign(9, 50.0);
  v.gains = gains::default_gains();
  return v;
}

struct Harness {
  /// `bus`: the vehicle interface the loop drives (default: a NullBus).
  explicit Harness(const vehicle::VehicleConfig& v, robot::Controller& controller, robot::Bus* bus = nullptr)
      : tele_shm(rt::ShmRegion::create(shm::telemetry_shm_name(v.name), shm::kTelemetryLayout)),
        gains_shm(rt::ShmRegion::create(shm::gains_shm_name(v.name), shm::kGainsLayout)),
        telemetry(tele_shm.construct<shm::TelemetryRegion>()),
        gains(gains_shm.construct<shm::GainsRegion>()),
        loop(v, bus != nullptr ? *bus : null_bus, controller, *telemetry, *gains, tele_shm) {
    telemetry->timing.init();
    gains->mailbox.write(shm::GainsMessage{0, v.gains});
  }
  /// Starts the loop without RT rights (not needed for these properties).
  void start() {
    rt::RtSetup s;
    s.policy = rt::RightsPolicy::kBestEffort;
    s.lock_memory = false;
    s.heap_prefault_bytes = 0;
    (void)thread.start(s, &robot::ControlLoop::run_thunk, &loop);
  }
  /// Pops everything available into `out`.
  void drain(std::vector<shm::TelemetrySample>& out) {
    shm::TelemetrySample x;
    while (telemetry->ring.pop(x)) out.push_back(x);
  }
  void wait_finished() {
    while (!loop.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    thread.join();
  }

  rt::ShmRegion tele_shm;
  rt::ShmRegion gains_shm;
  shm::TelemetryRegion* telemetry;
  shm::GainsRegion* gains;
  robot::NullBus null_bus;
  robot::ControlLoop loop;
  rt::RtThread thread;
};

void expect_safe_tail(const std::vector<shm::TelemetrySample>& s) {
  ASSERT_GE(s.size(), static_cast<std::size_t>(robot::ControlLoop::kSafeCycles));
  for (std::size_t i = s.size() - robot::ControlLoop::kSafeCycles; i < s.size(); ++i) {
    EXPECT_NE(s[i].fault_bits & shm::kFaultSafeStop, 0u) << "cycle " << s[i].cycle;
    for (double tau : s[i].tau_cmd_Nm) EXPECT_EQ(tau, 0.0) << "zero torque + brakes";
  }
}

/// Waits on what the loop did, not on the wall clock: a VM stall only makes
/// the wait longer (20 s at most). True once `done()` holds.
template <typename F>
bool wait_until(F&& done) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!done() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

TEST(ControlLoop, RealLoopCountsZeroAndAdoptsGains) {
  // The host's overrun policy (docs/rt.md): machine noise must not stop this test.
  const vehicle::VehicleConfig v = test_vehicle(rt::testing::host_overrun_limit().value_or(5));
  robot::ZeroTorqueController controller;
  Harness h(v, controller);
  h.start();
  std::vector<shm::TelemetrySample> samples;
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= 100; })) << "the loop did not run";
  gains::GainValues g = gains::default_gains();
  g[0] = 323.0;  // within max_step (200) of the default 400: the RT thread's own check passes
  h.gains->mailbox.write(shm::GainsMessage{7, g});  // version 2
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.gains_version.load() == 2u; }))
      << "the mailbox write was not adopted";
  const std::uint64_t adopted_at = h.telemetry->status.cycles.load();
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= adopted_at + 100; }));
  h.drain(samples);
  h.loop.request_stop();
  h.wait_finished();
  h.drain(samples);

  EXPECT_EQ(h.loop.end(), robot::LoopEnd::kStopped);
  EXPECT_EQ(h.loop.rt_counts().allocations, 0u);
  EXPECT_EQ(h.loop.rt_counts().frees, 0u);
  EXPECT_EQ(h.loop.rt_counts().locks, 0u);
  // Every cycle the loop ran is in the ring, in order (the count is what the
  // host delivered: at least the 200 waited for, plus the safe stop).
  EXPECT_EQ(samples.size(), h.telemetry->status.cycles.load());
  ASSERT_GE(samples.size(), 200u + robot::ControlLoop::kSafeCycles);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    ASSERT_EQ(samples[i].cycle, samples[i - 1].cycle + 1) << "no sample lost (nothing dropped)";
  }
  EXPECT_EQ(samples.front().gains_version, 1u) << "the vehicle file's gains";
  EXPECT_EQ(samples.back().gains_version, 2u) << "the mailbox write was adopted";
  EXPECT_EQ(h.telemetry->status.gains_version.load(), 2u);
  EXPECT_EQ(samples.back().rt_allocations, 0u);
  EXPECT_EQ(h.telemetry->ring.dropped(), 0u);
  EXPECT_EQ(h.telemetry->timing.of(rt::Phase::kWakeup).count(), samples.size());
  expect_safe_tail(samples);
  EXPECT_EQ(h.tele_shm.header().heartbeat.load(), samples.size());
}

// The mailbox is writable by any process of tandem-rt's uid (issue 16: 1e9
// and NaN were adopted within 4 ms): the RT thread adopts only a gain set
// within the table's ranges and counts the others, once per version.
TEST(ControlLoop, MailboxGainsOutsideTheTableAreNotAdopted) {
  const vehicle::VehicleConfig v = test_vehicle(rt::testing::host_overrun_limit().value_or(5));
  robot::ZeroTorqueController controller;
  Harness h(v, controller);
  h.start();
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= 50; })) << "the loop did not run";
  const gains::GainValues d = gains::default_gains();
  const auto kp = static_cast<std::size_t>(gains::Gain::task_kp_lin_1_s2);
  struct Bad {
    double value;
    const char* what;
  };
  const Bad bad[] = {{1e9, "above its maximum (2500)"},
                     {std::numeric_limits<double>::quiet_NaN(), "NaN"},
                     {std::numeric_limits<double>::infinity(), "inf"},
                     {-1.0, "below its minimum (0)"}};
  std::uint64_t refused = 0;
  for (const Bad& b : bad) {
    gains::GainValues g = d;
    g[kp] = b.value;
    h.gains->mailbox.write(shm::GainsMessage{11, g});
    ++refused;
    ASSERT_TRUE(wait_until([&] { return h.loop.gains_refused() == refused; })) << b.what << ": not refused";
    EXPECT_EQ(h.telemetry->status.gains_version.load(), 1u) << b.what << ": adopted";
  }
  const std::uint64_t at = h.telemetry->status.cycles.load();
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= at + 50; }));
  EXPECT_EQ(h.loop.gains_refused(), refused) << "each refused version counted once";
  gains::GainValues ok = d;
  ok[kp] = gains::kGainFields[kp].max;  // a large step, in range: max_step is tandem-side's rule
  h.gains->mailbox.write(shm::GainsMessage{12, ok});
  EXPECT_TRUE(wait_until([&] { return h.telemetry->status.gains_version.load() == 6u; }))
      << "a valid set after the refused ones is adopted";
  h.loop.request_stop();
  h.wait_finished();
  EXPECT_EQ(h.loop.end(), robot::LoopEnd::kStopped);
}

// Issue 16: ten signed requests of +max_step each took a gain from 400 to
// 2400 in 0.6 s, and a rogue mailbox write in range jumped at once. The RT
// thread now slews what the controller runs at max_step per second
// (gains::slew_towards), counted in cycles, so a stalled host only slows it.
class GainsRecorder final : public robot::Controller {
 public:
  void set_gains(const gains::Gains& g) noexcept override {
    kp.store(g.task_kp_lin_1_s2);
    calls.fetch_add(1);
  }
  robot::Command update(const robot::RobotState&, double) noexcept override { return {}; }
  std::atomic<double> kp{0.0};
  std::atomic<int> calls{0};
};

TEST(ControlLoop, ManyValidGainWritesCannotRampAGainFasterThanTheTable) {
  const vehicle::VehicleConfig v = test_vehicle(1000);
  GainsRecorder controller;
  Harness h(v, controller);
  h.start();
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= 20; }));
  ASSERT_EQ(controller.kp.load(), 400.0);
  const auto kp = static_cast<std::size_t>(gains::Gain::task_kp_lin_1_s2);
  const double rate_per_cycle = gains::kGainFields[kp].max_step * 1e-3;  // 200 per s at 1 kHz
  const std::uint64_t c0 = h.telemetry->status.cycles.load();
  gains::GainValues g = gains::default_gains();
  for (int i = 1; i <= 10; ++i) {  // 600, 800, ..., 2400: each +max_step, as tandem-side allows
    g[kp] = 400.0 + 200.0 * i;
    h.gains->mailbox.write(shm::GainsMessage{static_cast<std::uint64_t>(i), g});
    std::this_thread::sleep_for(std::chrono::milliseconds(6));
  }
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= c0 + 300; }));
  const double at = controller.kp.load();
  const std::uint64_t c1 = h.telemetry->status.cycles.load();
  EXPECT_GT(at, 400.0) << "it moves";
  EXPECT_LE(at, 400.0 + rate_per_cycle * static_cast<double>(c1 - c0 + 1) + 1e-9)
      << "no faster than max_step per second of cycles (" << c1 - c0 << " cycles)";
  EXPECT_EQ(h.telemetry->status.gains_version.load(), 11u) << "the last set is adopted as the target";
  // Back down to 450, from wherever it is: reached exactly, and then left alone.
  g[kp] = 450.0;
  h.gains->mailbox.write(shm::GainsMessage{20, g});
  ASSERT_TRUE(wait_until([&] { return controller.kp.load() == 450.0; })) << controller.kp.load();
  const int calls = controller.calls.load();
  const std::uint64_t c3 = h.telemetry->status.cycles.load();
  ASSERT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= c3 + 50; }));
  EXPECT_EQ(controller.calls.load(), calls) << "set_gains only while a gain moves, not every cycle";
  h.loop.request_stop();
  h.wait_finished();
}

class AllocatingController final : public robot::Controller {
 public:
  robot::Command update(const robot::RobotState&, double) noexcept override {
    sink_ = new int(1);  // the bug the guard must catch
    delete sink_;
    return {};
  }

 private:
  int* volatile sink_ = nullptr;
};

TEST(ControlLoop, AllocatingControllerIsCaughtAndStopsSafely) {
  const vehicle::VehicleConfig v = test_vehicle(1000);
  AllocatingController controller;
  Harness h(v, controller);
  h.start();
  h.wait_finished();  // stops on its own: the first allocation is a fault
  std::vector<shm::TelemetrySample> samples;
  h.drain(samples);
  EXPECT_EQ(h.loop.end(), robot::LoopEnd::kFault);
  EXPECT_GE(h.loop.rt_counts().allocations, 1u);
  EXPECT_GE(h.loop.rt_counts().frees, 1u);
  EXPECT_NE(h.telemetry->status.fault_bits.load() & shm::kFaultRtAllocation, 0u);
  ASSERT_FALSE(samples.empty());
  EXPECT_GE(samples.back().rt_allocations, 1u) << "the counters are published in telemetry";
  expect_safe_tail(samples);
}

class SlowController final : public robot::Controller {
 public:
  robot::Command update(const robot::RobotState&, double) noexcept override {
    const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(2500);
    while (std::chrono::steady_clock::now() < end) {
    }
    return {};
  }
};

TEST(ControlLoop, ConsecutiveOverrunsRaiseTheFault) {
  const vehicle::VehicleConfig v = test_vehicle(3);
  SlowController controller;  // 2.5 periods of work: every cycle overruns
  Harness h(v, controller);
  h.start();
  h.wait_finished();
  std::vector<shm::TelemetrySample> samples;
  h.drain(samples);
  EXPECT_EQ(h.loop.end(), robot::LoopEnd::kFault);
  EXPECT_NE(h.telemetry->status.fault_bits.load() & shm::kFaultOverrun, 0u);
  EXPECT_GE(h.loop.clock().overruns(), 3u);
  EXPECT_GE(h.loop.clock().skipped_periods(), 2 * h.loop.clock().overruns())
      << "missed periods skipped, not run";
  expect_safe_tail(samples);
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

// --check-rt's system-call count: the real loop makes none besides its
// allowlist; a controller that calls getpid() every cycle is counted.
class SyscallingController final : public robot::Controller {
 public:
  robot::Command update(const robot::RobotState&, double) noexcept override {
    (void)::getppid();  // a system call the cycle must not make
    return {};
  }
};

std::int64_t run_with_monitor(robot::Controller& controller) {
  const vehicle::VehicleConfig v = test_vehicle(1000);
  Harness h(v, controller);
  rt::SyscallMonitor monitor;
  monitor.start_supervisor();
  h.loop.set_syscall_monitor(&monitor);
  h.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  h.loop.request_stop();
  h.wait_finished();
  EXPECT_EQ(h.loop.syscall_monitor_error(), "");
  return h.loop.rt_syscalls();
}

TEST(ControlLoop, SystemCallsInTheRtSectionAreCounted) {
  robot::ZeroTorqueController quiet;
  EXPECT_EQ(run_with_monitor(quiet), 0);
  SyscallingController noisy;
  EXPECT_GE(run_with_monitor(noisy), 50) << "one getppid per cycle, ~200 cycles + safe cycles";
}

// Issue 16, "torques not checked before the write": a NaN torque passes
// std::clamp; before this check it reached the bus with the brakes
// released. Now the cycle that computed it sends brakes instead, raises
// torque-not-finite and the loop ends in its safe state.
class NanController final : public robot::Controller {
 public:
  explicit NanController(double bad) : bad_(bad) {}
  robot::Command update(const robot::RobotState&, double) noexcept override {
    robot::Command c;
    c.tau_Nm.fill(1.0);
    if (++cycles_ >= 50) c.tau_Nm[4] = bad_;
    return c;
  }

 private:
  double bad_;
  int cycles_ = 0;
};

// Records what reaches the vehicle interface.
class RecordingBus final : public robot::Bus {
 public:
  [[nodiscard]] robot::IoStatus read(robot::RobotState& s) noexcept override {
    s.ready = true;
    return robot::IoStatus::kOk;
  }
  [[nodiscard]] robot::IoStatus write(const robot::Command& cmd) noexcept override {
    bool finite = true;
    for (const double t : cmd.tau_Nm) finite = finite && std::isfinite(t);
    if (!finite) ++nonfinite_writes;
    if (!cmd.brakes) ++released_writes;
    if (cmd.brakes) ++brake_writes;
    return robot::IoStatus::kOk;
  }
  std::atomic<int> nonfinite_writes{0}, released_writes{0}, brake_writes{0};
};

void expect_never_sent(double bad) {
  SCOPED_TRACE("torque " + std::to_string(bad));
  const vehicle::VehicleConfig v = test_vehicle(1000);
  NanController controller(bad);
  RecordingBus bus;
  Harness h(v, controller, &bus);
  h.start();
  // The fault ends the loop by itself; without it the loop would run on.
  // Judged on the cycles the host delivered, not on wall time: a loop still
  // running 1000 cycles after the bad torque did not stop on it (the wall
  // clock only bounds a host that delivers nothing).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!h.loop.finished() && h.telemetry->status.cycles.load() < 1050 &&
         std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_TRUE(h.loop.finished()) << "the loop did not stop on the non-finite torque";
  h.loop.request_stop();
  h.wait_finished();
  std::vector<shm::TelemetrySample> samples;
  h.drain(samples);
  EXPECT_EQ(h.loop.end(), robot::LoopEnd::kFault);
  EXPECT_EQ(bus.nonfinite_writes.load(), 0) << "a NaN torque reached the bus";
  EXPECT_EQ(bus.released_writes.load(), 49) << "the 49 finite cycles, then brakes only";
  EXPECT_GE(bus.brake_writes.load(), 1 + robot::ControlLoop::kSafeCycles);
  ASSERT_GE(samples.size(), 50u) << "no telemetry";
  const shm::TelemetrySample& at = samples[49];
  EXPECT_NE(at.fault_bits & shm::kFaultTorque, 0u) << "raised in the cycle that computed it";
  for (std::size_t j = 0; j < v.n_joints; ++j) EXPECT_EQ(at.tau_cmd_Nm[j], 0.0) << "joint " << j;
  EXPECT_EQ(samples[48].fault_bits, 0u);
  expect_safe_tail(samples);
}

// NaN, and ±inf, which std::clamp would turn into the full torque limit.
TEST(ControlLoop, ANonFiniteTorqueIsNeverSentAndStopsTheLoop) {
  expect_never_sent(std::numeric_limits<double>::quiet_NaN());
  expect_never_sent(std::numeric_limits<double>::infinity());
  expect_never_sent(-std::numeric_limits<double>::infinity());
  EXPECT_EQ(shm::fault_name(shm::kFaultTorque), "torque-not-finite");
}

// Issue 16: the safe stop ended after a fixed 20 cycles and said "safe state
// reached" without looking at a statusword. Now it ends when the bus says
// every drive is disabled (and not before kSafeCycles), or after
// kSafeConfirmTimeout_ns with an NMT stop to every node.
class ConfirmingBus final : public robot::Bus {
 public:
  /// Confirms once it has seen `confirm_after` disabling writes (0: never).
  explicit ConfirmingBus(int confirm_after, double dq = 0.0) : confirm_after_(confirm_after), dq_(dq) {}
  [[nodiscard]] robot::IoStatus read(robot::RobotState& s) noexcept override {
    s.ready = true;
    for (std::size_t i = 0; i < s.n_joints; ++i) s.dq_rad_s[i] = dq_;
    if (fault_after > 0 && ++reads >= fault_after) {  // a drive drops out (its quick stop)
      s.fault_bits = shm::kFaultDriveDropout;
      return robot::IoStatus::kFault;
    }
    return robot::IoStatus::kOk;
  }
  int fault_after = 0;  ///< reads before the drop-out (0: never)
  int reads = 0;
  [[nodiscard]] robot::IoStatus write(const robot::Command& cmd) noexcept override {
    if (cmd.brakes) {
      ++brake_writes;
    } else if (brake_writes.load() > 0) {
      ++released_after_brakes;
    }
    // A damping drive slows down: the speed the next read reports.
    if (!cmd.brakes && cmd.tau_Nm[3] != 0.0) {
      ++damping_writes;
      last_damping_tau = cmd.tau_Nm[3];
      dq_.store(dq_.load() * 0.99);
    }
    return robot::IoStatus::kOk;
  }
  [[nodiscard]] bool drives_disabled() const noexcept override {
    return confirm_after_ > 0 && brake_writes.load() >= confirm_after_;
  }
  void stop_nodes() noexcept override { ++nmt_stops; }
  std::atomic<int> brake_writes{0}, released_after_brakes{0}, nmt_stops{0}, damping_writes{0};
  std::atomic<double> last_damping_tau{0.0};

 private:
  int confirm_after_;
  std::atomic<double> dq_;
};

struct SafeStopRun {
  robot::SafeEnd end;
  std::uint64_t safe_cycles;
  std::vector<shm::TelemetrySample> samples;
};

SafeStopRun stop_after_100(const vehicle::VehicleConfig& v, ConfirmingBus& bus) {
  robot::ZeroTorqueController controller;
  Harness h(v, controller, &bus);
  h.start();
  EXPECT_TRUE(wait_until([&] { return h.telemetry->status.cycles.load() >= 100; }));
  h.loop.request_stop();
  h.wait_finished();
  SafeStopRun r{h.loop.safe_end(), h.loop.safe_stop_cycles(), {}};
  h.drain(r.samples);
  return r;
}

TEST(ControlLoop, TheSafeStopEndsWhenEveryDriveSaysDisabled) {
  const vehicle::VehicleConfig v = test_vehicle(1000);
  ConfirmingBus bus(35);  // a drive that needs 35 cycles to report disabled
  const SafeStopRun r = stop_after_100(v, bus);
  EXPECT_EQ(r.end, robot::SafeEnd::kConfirmed);
  EXPECT_EQ(bus.brake_writes.load(), 35) << "ended in the cycle the drives confirmed, not after 20";
  EXPECT_EQ(r.safe_cycles, 35u);
  EXPECT_EQ(bus.nmt_stops.load(), 0);
  EXPECT_EQ(bus.released_after_brakes.load(), 0) << "once disabling, only disabling";
  expect_safe_tail(r.samples);
  // A bus that confirms at once still gets kSafeCycles of the disabling command.
  ConfirmingBus quick(1);
  const SafeStopRun q = stop_after_100(v, quick);
  EXPECT_EQ(q.end, robot::SafeEnd::kConfirmed);
  EXPECT_EQ(quick.brake_writes.load(), robot::ControlLoop::kSafeCycles);
}

TEST(ControlLoop, AnUnconfirmedSafeStopEndsWithNmtStopAfterItsTimeout) {
  const vehicle::VehicleConfig v = test_vehicle(1000);
  ConfirmingBus bus(0);  // never says disabled (a stuck or silent drive)
  const SafeStopRun r = stop_after_100(v, bus);
  EXPECT_EQ(r.end, robot::SafeEnd::kNodesStopped);
  const auto timeout_cycles = robot::ControlLoop::kSafeConfirmTimeout_ns / v.rt.period_ns;
  const auto tail = robot::ControlLoop::kNmtStopCycles;
  EXPECT_EQ(bus.brake_writes.load(), timeout_cycles + tail) << "the timeout, then the NMT stop's tail";
  EXPECT_EQ(bus.nmt_stops.load(), 1) << "once, at the timeout";
  EXPECT_EQ(r.safe_cycles, static_cast<std::uint64_t>(timeout_cycles + tail));
  expect_safe_tail(r.samples);
}

// safe_state = "joint_damping" ended with the drives enabled, the brakes off
// and a last non-zero torque. Now the damping phase ends when the joints are
// slow (or after kDampingMax_ns) and the stop ends disabled like any other.
TEST(ControlLoop, JointDampingDampsThenDisables) {
  vehicle::VehicleConfig v = test_vehicle(1000);
  v.limits.safe_state = vehicle::SafeState::kJointDamping;
  v.limits.safe_damping_Nms_rad = 10.0;
  {
    ConfirmingBus bus(1, 0.5);  // 0.5 rad/s, slowing 1 % per damping cycle
    const SafeStopRun r = stop_after_100(v, bus);
    EXPECT_EQ(r.end, robot::SafeEnd::kConfirmed);
    // 0.5 * 0.99^k < 0.05 from k = 230 on.
    EXPECT_NEAR(bus.damping_writes.load(), 230, 2);
    EXPECT_LT(bus.last_damping_tau.load(), 0.0) << "damping opposes the motion";
    EXPECT_EQ(bus.released_after_brakes.load(), 0);
    EXPECT_EQ(bus.brake_writes.load(), robot::ControlLoop::kSafeCycles);
    ASSERT_FALSE(r.samples.empty());
    for (std::size_t j = 0; j < v.n_joints; ++j) EXPECT_EQ(r.samples.back().tau_cmd_Nm[j], 0.0);
  }
  {
    // A joint that never slows: damped for kDampingMax_ns at most, then disabled.
    v.limits.safe_damping_Nms_rad = 0.0;  // no damping force: it keeps its 0.5 rad/s
    ConfirmingBus bus(1, 0.5);
    const SafeStopRun r = stop_after_100(v, bus);
    EXPECT_EQ(r.end, robot::SafeEnd::kConfirmed);
    EXPECT_EQ(bus.brake_writes.load(), robot::ControlLoop::kSafeCycles);
    EXPECT_EQ(r.safe_cycles, static_cast<std::uint64_t>(robot::ControlLoop::kDampingMax_ns / v.rt.period_ns +
                                                        robot::ControlLoop::kSafeCycles));
  }
  {
    // A stop caused by a drive (here: it dropped out) is never damped:
    // damping enables the drives, which would walk that drive back up.
    v.limits.safe_damping_Nms_rad = 10.0;
    ConfirmingBus bus(1, 0.5);
    bus.fault_after = 50;
    robot::ZeroTorqueController controller;
    Harness h(v, controller, &bus);
    h.start();
    h.wait_finished();
    EXPECT_EQ(h.loop.end(), robot::LoopEnd::kFault);
    EXPECT_EQ(bus.damping_writes.load(), 0);
    EXPECT_EQ(bus.released_after_brakes.load(), 0);
    EXPECT_EQ(bus.brake_writes.load(), robot::ControlLoop::kSafeCycles) << "brakes from the fault's cycle on";
  }
}

}  // namespace
// The plant clock (tandem-rt --clock plant): a cycle starts when the bus's
// feedback wait returns, not on a deadline; the loop's clock is cycle x T
// (the team clock); a plant that stops answering is a silent drive.
class PlantBus final : public robot::Bus {
 public:
  explicit PlantBus(int steps) : steps_(steps) {}
  [[nodiscard]] robot::IoStatus read(robot::RobotState& s) noexcept override {
    s.ready = true;
    return robot::IoStatus::kOk;
  }
  [[nodiscard]] robot::IoStatus write(const robot::Command&) noexcept override {
    return robot::IoStatus::kOk;
  }
  [[nodiscard]] robot::FeedbackWait await_feedback(std::int64_t, std::int64_t) noexcept override {
    return ++waits <= steps_ ? robot::FeedbackWait::kComplete : robot::FeedbackWait::kNothing;
  }
  std::atomic<int> waits{0};

 private:
  int steps_;
};

class ClockRecorder final : public robot::Controller {
 public:
  robot::Command update(const robot::RobotState& s, double) noexcept override {
    if (n_ < clocks.size()) clocks[n_++] = s.clock_s;
    return {};
  }
  [[nodiscard]] bool done() const noexcept override { return done_after > 0 && n_ >= done_after; }
  std::array<double, 4096> clocks{};
  std::size_t done_after = 0;
  [[nodiscard]] std::size_t count() const noexcept { return n_; }

 private:
  std::size_t n_ = 0;
};

TEST(ControlLoop, PlantClockCyclesOnFeedbackAndStopsWhenThePlantDoes) {
  const vehicle::VehicleConfig v = test_vehicle(5);
  ClockRecorder controller;
  PlantBus bus(300);
  Harness h(v, controller, &bus);
  h.loop.set_clock_source(robot::ClockSource::kPlant);
  const auto t0 = std::chrono::steady_clock::now();
  h.start();
  h.wait_finished();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(h.loop.end(), robot::LoopEnd::kFault);
  EXPECT_NE(h.loop.faults() & shm::kFaultDriveSilent, 0u) << "the plant stopped: a silent drive";
  // Cycle 0 sends the first SYNC without waiting; cycles 1..300 each read a
  // plant step; the 301st wait finds nothing, and that cycle starts the safe stop.
  ASSERT_EQ(controller.count(), 301u) << "one law cycle per plant step, then none in the safe state";
  for (std::size_t c = 0; c < controller.count(); ++c)
    ASSERT_DOUBLE_EQ(controller.clocks[c], static_cast<double>(c) * 1e-3) << "cycle " << c;
  EXPECT_EQ(h.loop.clock().overruns(), 0u) << "no deadlines on the plant clock";
  // The waits return at once (no deadline to sleep to): a generous bound
  // only, as every wall-time check on this shared host (0.32 s of real time).
  EXPECT_LT(wall_s, 30.0);
}

TEST(ControlLoop, StopsInTheCycleTheTaskIsDone) {
  const vehicle::VehicleConfig v = test_vehicle(1000);
  ClockRecorder controller;
  controller.done_after = 40;
  PlantBus bus(1'000'000);
  Harness h(v, controller, &bus);
  h.loop.set_clock_source(robot::ClockSource::kPlant);
  h.loop.set_stop_when_done(true);
  h.start();
  h.wait_finished();
  std::vector<shm::TelemetrySample> samples;
  h.drain(samples);
  EXPECT_EQ(h.loop.end(), robot::LoopEnd::kStopped);
  EXPECT_EQ(controller.count(), 40u) << "no law cycle after the task was done";
  ASSERT_EQ(samples.size(), 40u + robot::ControlLoop::kSafeCycles);
  expect_safe_tail(samples);
}

}  // namespace tandem
