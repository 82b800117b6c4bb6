#include "robot/control_loop.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>

#include "rt/timespec.hpp"

namespace tandem::robot {

static_assert(shm::kMaxJoints == vehicle::kMaxJoints,
              "a telemetry sample holds every joint a vehicle file may have");

namespace {

std::int64_t realtime_us() noexcept {
  return rt::realtime_ns() / 1000;
}

std::int32_t clamp_ns(std::int64_t ns) noexcept {
  return static_cast<std::int32_t>(std::clamp<std::int64_t>(ns, 0, INT32_MAX));
}

}  // namespace

ControlLoop::ControlLoop(const vehicle::VehicleConfig& vehicle, Bus& bus, Controller& controller,
                         shm::TelemetryRegion& telemetry, const shm::GainsRegion& gains,
                         rt::ShmRegion& heartbeat) noexcept
    : vehicle_(vehicle),
      bus_(bus),
      controller_(controller),
      telemetry_(telemetry),
      gains_box_(gains),
      heartbeat_(heartbeat),
      clock_(vehicle.rt.period_ns, vehicle.rt.overrun_limit),
      dt_s_(static_cast<double>(vehicle.rt.period_ns) * 1e-9),
      gains_(vehicle.gains),
      gains_target_(vehicle.gains),
      damping_max_cycles_(std::max<std::int64_t>(1, kDampingMax_ns / vehicle.rt.period_ns)),
      confirm_timeout_cycles_(
          std::max<std::int64_t>(kSafeCycles, kSafeConfirmTimeout_ns / vehicle.rt.period_ns)) {
  state_.n_joints = static_cast<std::uint32_t>(vehicle.n_joints);
}

Command ControlLoop::safe_command(const RobotState& s) noexcept {
  Command c;
  // Damping needs the drives enabled (write() enables them for a command
  // without brakes): never for a drive that dropped out, faulted, went
  // silent or a bus that is off (it would walk a quick-stopped drive back
  // up), nor after a torque or dynamics fault; such a cause, at the start
  // or during the phase, goes straight to brakes.
  constexpr std::uint32_t kNoDamping = shm::kFaultDriveDropout | shm::kFaultDrive | shm::kFaultDriveSilent |
                                       shm::kFaultBusOff | shm::kFaultTorque | shm::kFaultDynamics;
  if ((faults_ & kNoDamping) != 0) damping_ = false;
  if (damping_) {
    double fastest = 0.0;
    bool finite_state = true;  // a damping torque from NaN would not be finite: brakes at once
    for (std::size_t i = 0; i < vehicle_.n_joints; ++i) {
      finite_state = finite_state && std::isfinite(s.dq_rad_s[i]);
      fastest = std::max(fastest, std::abs(s.dq_rad_s[i]));
    }
    if (!finite_state || fastest < kDampedSpeed || ++damping_cycles_ > damping_max_cycles_) damping_ = false;
  }
  if (damping_) {
    for (std::size_t i = 0; i < vehicle_.n_joints; ++i)
      c.tau_Nm[i] = -vehicle_.limits.safe_damping_Nms_rad * s.dq_rad_s[i];  // checked and clamped in cycle()
  } else {
    c.brakes = true;  // zero torque + brakes: the drives are disabled
  }
  return c;
}

bool ControlLoop::continue_safe_stop(const Command& sent) noexcept {
  if (!sent.brakes) return true;  // damping: the drives stay enabled
  ++brake_cycles_;
  // The statusword read this cycle answers the controlword of the last:
  // kSafeCycles is more than that one cycle, and keeps the command going
  // while drives with a slower state machine follow.
  SafeEnd end = SafeEnd::kNone;
  if (nmt_stop_left_ > 0) {
    // Cycles go on after the NMT stop (the stopped nodes ignore their
    // RPDOs and SYNC): a lock-step plant steps on SYNC only and would
    // otherwise never take the stop.
    if (--nmt_stop_left_ == 0) end = SafeEnd::kNodesStopped;
  } else if (brake_cycles_ >= kSafeCycles && bus_.drives_disabled()) {
    end = SafeEnd::kConfirmed;
  } else if (brake_cycles_ >= confirm_timeout_cycles_) {
    bus_.stop_nodes();
    nmt_stop_left_ = kNmtStopCycles;
  }
  if (end == SafeEnd::kNone) return true;
  safe_end_.store(end, std::memory_order_release);
  return false;
}

bool ControlLoop::finite(const Command& cmd) const noexcept {
  for (std::size_t i = 0; i < vehicle_.n_joints; ++i)
    if (!std::isfinite(cmd.tau_Nm[i])) return false;
  return true;
}

void ControlLoop::clamp(Command& cmd) const noexcept {
  for (std::size_t i = 0; i < vehicle_.n_joints; ++i) {
    const double m = vehicle_.limits.tau_max[i];
    cmd.tau_Nm[i] = std::clamp(cmd.tau_Nm[i], -m, m);
  }
}

void ControlLoop::poll_gains() noexcept {
  shm::GainsMessage msg;
  std::uint64_t version = 0;
  // One attempt: a write in progress (kBusy) is picked up next cycle.
  if (gains_box_.mailbox.try_read(msg, version, gains_seen_version_) == rt::ReadResult::kOk) {
    gains_seen_version_ = version;
    // tandem-side validated it; this process checks again what shared
    // memory holds (every version: a write may come before the first cycle).
    if (gains::first_out_of_range(msg.values) != gains::kNumGains) {
      gains_refused_.store(gains_refused_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return;
    }
    gains_target_ = msg.values;
    gains_version_ = version;
  }
  // The running set follows at the table's rate (gains::slew_towards), so
  // neither a burst of valid requests nor a rogue mailbox write jumps a
  // gain; set_gains only while it moves.
  if (gains::slew_towards(gains_, gains_target_, dt_s_)) controller_.set_gains(gains::to_gains(gains_));
}

void ControlLoop::publish(const RobotState& s, const Command& cmd, const rt::Tick& tick,
                          const std::array<std::int32_t, rt::kPhaseCount>& phase_ns) noexcept {
  shm::TelemetrySample x;
  x.stamp_us = realtime_us();
  x.mono_ns = tick.wake_ns;
  x.cycle = tick.cycle;
  x.n_joints = s.n_joints;
  x.q_rad = s.q_rad;
  x.dq_rad_s = s.dq_rad_s;
  x.tau_cmd_Nm = cmd.tau_Nm;
  x.tau_meas_Nm = s.tau_meas_Nm;
  x.wrench_sensor_N_Nm = s.wrench_sensor_N_Nm;
  x.quat_world_ee = {1, 0, 0, 0};
  x.quat_world_ee_d = {1, 0, 0, 0};
  x.gains_applied.fill(std::numeric_limits<double>::quiet_NaN());  // a controller without gains leaves NaN
  controller_.fill_telemetry(x);
  x.fault_bits = faults_ | s.fault_bits;
  x.consecutive_overruns = static_cast<std::uint32_t>(clock_.consecutive_overruns());
  x.gains_version = gains_version_;
  x.ring_dropped = telemetry_.ring.dropped();
  x.overruns = clock_.overruns();
  x.skipped_periods = clock_.skipped_periods();
  x.rt_allocations = counts_.allocations;
  x.rt_locks = counts_.locks;
  x.phase_ns = phase_ns;
  (void)telemetry_.ring.push(x);  // full ring: dropped and counted, never waited for
}

void ControlLoop::begin() noexcept {
  poll_gains();                                    // the gains written before start (version 1)
  gains_ = gains_target_;                          // taken whole: the robot has not moved yet
  controller_.set_gains(gains::to_gains(gains_));  // for cycle 0
  telemetry_.status.running.store(1, std::memory_order_release);
  // The seccomp filter goes on before the section; its own setup calls
  // (prctl, seccomp, the string of a refusal) are outside it.
  counting_syscalls_ = monitor_ != nullptr &&
                       monitor_->attach_to_this_thread(rt::SyscallMonitor::rt_allowlist(), monitor_error_);
  usage_start_ = rt::thread_usage();  // a syscall: only at the section boundaries
  syscalls_start_ = counting_syscalls_ ? monitor_->total() : 0;
  // Bracketed by two monotonic reads: a preemption between the reads would
  // shift the team clock (and the cycle grid) by its length.
  for (int tries = 0; tries < 5; ++tries) {
    const std::int64_t m0 = rt::monotonic_ns();
    const std::int64_t r = rt::realtime_ns();
    const std::int64_t m1 = rt::monotonic_ns();
    epoch_offset_ns_ = r - (m0 + (m1 - m0) / 2);
    if (m1 - m0 < 20'000) break;
  }
  base_ = rt::thread_guard_counts();  // everything after this line is the RT section
}

bool ControlLoop::cycle(const rt::Tick& tick) noexcept {
  shm::RtStatus& st = telemetry_.status;
  rt::PhaseStats& stats = telemetry_.timing;
  RobotState& state = state_;
  Command& cmd = cmd_;
  std::array<std::int32_t, rt::kPhaseCount>& ph = phase_ns_;
  const std::int64_t t0 = rt::monotonic_ns();
  ph[static_cast<std::size_t>(rt::Phase::kWakeup)] = clamp_ns(tick.latency_ns);

  if (first_deadline_ns_ < 0) first_deadline_ns_ = tick.deadline_ns;
  if (clock_source_ == ClockSource::kPlant)
    state.clock_s = static_cast<double>(tick.cycle) * dt_s_;
  else if (epoch_clock_)
    state.clock_s = static_cast<double>(tick.deadline_ns + epoch_offset_ns_) * 1e-9;
  else
    state.clock_s = static_cast<double>(tick.deadline_ns - first_deadline_ns_) * 1e-9;
  const IoStatus rx = bus_.read(state);
  const std::int64_t t1 = rt::monotonic_ns();

  if (clock_.overrun_fault()) faults_ |= shm::kFaultOverrun;
  // A stop from outside (a team member faulted): one relaxed load per cycle.
  if (gains_box_.stop_request.load(std::memory_order_relaxed) != shm::kStopNone)
    faults_ |= shm::kFaultTeamStop;
  if (rx == IoStatus::kFault) faults_ |= state.fault_bits;
  if (!safe_ &&
      (faults_ != 0 || stop_.load(std::memory_order_acquire) || (stop_when_done_ && controller_.done()))) {
    safe_ = true;  // never resumes without a restart
    why_ = faults_ != 0 ? LoopEnd::kFault : LoopEnd::kStopped;
    faults_ |= shm::kFaultSafeStop;
    damping_ = vehicle_.limits.safe_state == vehicle::SafeState::kJointDamping;
    safe_start_cycle_ = tick.cycle;
  }
  // The dynamics phase: the controller's model quantities at this state.
  const std::uint32_t dyn_faults = safe_ ? 0u : controller_.prepare(state);
  const std::int64_t t2 = rt::monotonic_ns();
  faults_ |= dyn_faults;           // the safe state takes over from the next cycle
  if (safe_ || dyn_faults != 0) {  // no law on dynamics that failed
    cmd = safe_command(state);
  } else {
    cmd = controller_.update(state, dt_s_);
    faults_ |= cmd.fault_bits;  // the safe state takes over from the next cycle
  }
  // Nothing non-finite reaches a drive, checked before the clamp: NaN passes
  // std::clamp (and would be encoded as some count with the brakes
  // released), and an infinite torque would become the full torque limit.
  if (finite(cmd)) {
    clamp(cmd);
  } else {
    faults_ |= shm::kFaultTorque;
    cmd = Command{};
    cmd.brakes = true;
  }
  const std::int64_t t3 = rt::monotonic_ns();
  (void)bus_.write(cmd);
  const std::int64_t t4 = rt::monotonic_ns();

  counts_ = rt::thread_guard_counts() - base_;
  if (counts_.allocations != 0 || counts_.locks != 0) faults_ |= shm::kFaultRtAllocation;
  ph[static_cast<std::size_t>(rt::Phase::kReceive)] = clamp_ns(t1 - t0);
  ph[static_cast<std::size_t>(rt::Phase::kDynamics)] = clamp_ns(t2 - t1);
  ph[static_cast<std::size_t>(rt::Phase::kControl)] = clamp_ns(t3 - t2);
  ph[static_cast<std::size_t>(rt::Phase::kSend)] = clamp_ns(t4 - t3);
  publish(state, cmd, tick, ph);
  poll_gains();
  heartbeat_.beat();
  const std::int64_t t5 = rt::monotonic_ns();
  ph[static_cast<std::size_t>(rt::Phase::kIpc)] = clamp_ns(t5 - t4);
  ph[static_cast<std::size_t>(rt::Phase::kCycle)] = clamp_ns(t5 - tick.deadline_ns);
  for (std::size_t i = 0; i < rt::kPhaseCount; ++i) stats.hist[i].record(ph[i]);

  max_consecutive_ =
      std::max<std::uint64_t>(max_consecutive_, static_cast<std::uint64_t>(clock_.consecutive_overruns()));
  st.cycles.store(tick.cycle + 1, std::memory_order_relaxed);
  st.overruns.store(clock_.overruns(), std::memory_order_relaxed);
  st.max_consecutive_overruns.store(max_consecutive_, std::memory_order_relaxed);
  st.rt_allocations.store(counts_.allocations, std::memory_order_relaxed);
  st.rt_locks.store(counts_.locks, std::memory_order_relaxed);
  st.gains_version.store(gains_version_, std::memory_order_relaxed);
  st.fault_bits.store(faults_, std::memory_order_relaxed);
  if (!safe_ || continue_safe_stop(cmd)) return true;
  safe_stop_cycles_ = tick.cycle + 1 - safe_start_cycle_;
  return false;
}

void ControlLoop::finish() noexcept {
  if (counting_syscalls_) syscalls_ = static_cast<std::int64_t>(monitor_->total() - syscalls_start_);
  usage_ = rt::thread_usage() - usage_start_;
  telemetry_.status.running.store(0, std::memory_order_release);
  end_.store(why_, std::memory_order_release);
}

void ControlLoop::run_plant_clock() noexcept {
  rt::Tick tick;
  for (std::uint64_t c = 0;; ++c) {
    // Cycle 0 sends the first SYNC; every later one reads the plant's answer
    // to the previous. In the safe state the wait is short: the drives'
    // disable goes out whether or not the plant still steps.
    if (c > 0) {
      const std::int64_t timeout = safe_    ? 2 * vehicle_.rt.period_ns
                                   : c == 1 ? kPlantFirstTimeout_ns
                                            : kPlantTimeout_ns;
      // A plant that stopped stepping (a team member's controller ended, or
      // tandem-sim did) is the plant clock's silent drive: no heartbeat
      // watchdog would fire while the simulated drives still send them, and
      // await_feedback counts feedback only, not heartbeats.
      if (bus_.await_feedback(timeout, kPlantGrace_ns) == FeedbackWait::kNothing && !safe_)
        faults_ |= shm::kFaultDriveSilent;
    }
    tick.cycle = c;
    tick.wake_ns = rt::monotonic_ns();
    tick.deadline_ns = tick.wake_ns;
    tick.latency_ns = 0;
    if (!cycle(tick)) break;
  }
}

void ControlLoop::run() noexcept {
  begin();
  if (clock_source_ == ClockSource::kPlant) {
    run_plant_clock();
  } else {
    // The team clock: cycles on the CLOCK_REALTIME period grid, in phase
    // with every other vehicle's (the same team-clock instants each cycle).
    if (epoch_clock_)
      clock_.start_aligned(epoch_offset_ns_);
    else
      clock_.start();
    while (cycle(clock_.wait())) {
    }
  }
  finish();
}

}  // namespace tandem::robot
