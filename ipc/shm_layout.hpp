#pragma once
// Shared memory between tandem-rt (owner, creates both regions) and
// tandem-side (peer). Two POSIX shm regions per vehicle, each an
// rt::ShmRegion (header: magic, layout name + version, sizes, writer pid,
// heartbeat) followed by one of the payload structs below:
//
//   /tandem-<vehicle>-telemetry  TelemetryRegion: SPSC ring of TelemetrySample
//                                (RT pushes, side pops), per-phase histograms
//                                and RT status counters (RT writes, side reads)
//   /tandem-<vehicle>-gains      GainsRegion: seqlock mailbox holding one
//                                validated gain set (side writes, RT reads at a
//                                cycle boundary and echoes the version in
//                                TelemetrySample::gains_version and
//                                RtStatus::gains_version). Version 1 is the
//                                vehicle file's gains, written by tandem-rt
//                                before it publishes the region. And a stop
//                                request (side writes, RT reads every cycle).
//
// Any change to these structs must bump the layout version: attaching with
// another version or size is refused with both layouts named. docs/rt.md.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "gains/table.hpp"
#include "rt/phase_stats.hpp"
#include "rt/seqlock_mailbox.hpp"
#include "rt/shm_region.hpp"
#include "rt/spsc_ring.hpp"

namespace tandem::shm {

/// Joint capacity of a sample: x_b, y_b, theta_b and up to 13 arm joints
/// (the vehicle file's and the dynamics' maximum; robot/ asserts they agree).
/// A sample's n_joints says how many entries are used.
inline constexpr std::size_t kMaxJoints = 16;
inline constexpr std::size_t kTelemetryCapacity = 4096;  ///< 4 s at 1 kHz

/// Fault bits of TelemetrySample::fault_bits (drivers and control add theirs).
enum FaultBit : std::uint32_t {
  kFaultOverrun = 1U << 0,       ///< rt.overrun_limit consecutive overruns
  kFaultRtAllocation = 1U << 1,  ///< heap allocation or lock seen in the RT section
  kFaultDriveSilent = 1U << 2,   ///< a drive's feedback or heartbeat stopped (watchdog)
  kFaultDrive = 1U << 3,         ///< a drive reported a fault (EMCY or CiA 402 fault state)
  kFaultBusOff = 1U << 4,        ///< a bus went bus-off, or its interface went down
  kFaultFtSensor = 1U << 5,      ///< the F/T sensor is stale, saturated or faulty during a force task
  kFaultDynamics = 1U << 6,      ///< the dynamics failed (non-finite state, singular A)
  kFaultLimits = 1U << 7,        ///< a hard joint position or velocity limit was crossed
  kFaultTorque = 1U << 8,        ///< a commanded torque was not finite (never sent: brakes instead)
  kFaultTeam = 1U << 9,          ///< the team task cannot be followed (drives up after the common start)
  kFaultTeamStop = 1U << 10,     ///< stopped from outside the loop: a team member faulted (tandem-side)
  /// A drive left operation-enabled while enabled, without a fault: its own
  /// quick stop, STO, a local disable. Without this bit the master would
  /// walk it back up to operation-enabled with the law's torque.
  kFaultDriveDropout = 1U << 11,
  kFaultSafeStop = 1U << 31,  ///< the robot is in (or driving to) its safe state
};

/// Warning bits of TelemetrySample::warning_bits: worth a look, not a stop.
enum WarningBit : std::uint32_t {
  kWarnPostureOutOfBand = 1U << 0,  ///< |q_arm - q_arm,nom| > limits.posture_band_rad (THEORY.md 6.3)
};

/// The name of one fault bit as tandem-rt's summary and tandem-side's fault
/// messages print it ("drive-silent"); "" for a bit without a name.
[[nodiscard]] constexpr std::string_view fault_name(std::uint32_t bit) noexcept {
  switch (bit) {
    case kFaultOverrun:
      return "overrun";
    case kFaultRtAllocation:
      return "rt-allocation";
    case kFaultDriveSilent:
      return "drive-silent";
    case kFaultDrive:
      return "drive-fault";
    case kFaultBusOff:
      return "bus-off";
    case kFaultFtSensor:
      return "ft-sensor";
    case kFaultDynamics:
      return "dynamics";
    case kFaultLimits:
      return "joint-limit";
    case kFaultTorque:
      return "torque-not-finite";
    case kFaultTeam:
      return "team";
    case kFaultTeamStop:
      return "team-stop";
    case kFaultDriveDropout:
      return "drive-dropped-out";
    case kFaultSafeStop:
      return "safe-stop";
    default:
      return "";
  }
}

/// One control cycle; field names and units mirror msgs/lcmt_state.lcm.
/// Spatial 6-vectors are [angular; linear].
struct TelemetrySample {
  std::int64_t stamp_us = 0;   ///< CLOCK_REALTIME at the start of the cycle, us since epoch
  std::int64_t mono_ns = 0;    ///< CLOCK_MONOTONIC wake-up time, ns
  std::uint64_t cycle = 0;     ///< consecutive; a gap on the reader side = a drop
  std::uint32_t n_joints = 0;  ///< entries used in the four joint arrays
  std::array<double, kMaxJoints> q_rad{};
  std::array<double, kMaxJoints> dq_rad_s{};
  std::array<double, kMaxJoints> tau_cmd_Nm{};
  std::array<double, kMaxJoints> tau_meas_Nm{};
  std::array<double, 3> p_world_ee_m{};
  std::array<double, 4> quat_world_ee{};  ///< w, x, y, z
  std::array<double, 3> p_world_ee_d_m{};
  std::array<double, 4> quat_world_ee_d{};
  std::array<double, 6> wrench_sensor_N_Nm{};
  double sigma_w = 0.0;      ///< vehicle+arm along the motion
  double sigma_w_arm = 0.0;  ///< arm alone (base locked), same direction
  std::array<double, 6>
      wrench_at_P_N_Nm{};          ///< filtered, gravity-compensated, robot on environment, world, at P
  std::int32_t task_phase = 0;     ///< control::TaskPhase
  double posture_error_rad = 0.0;  ///< |q_arm - q_arm,nom| (THEORY 6.1)
  double m_min_1_kg = 0.0;         ///< the task's conditioning (smallest eigenvalue of Λ⁻¹, ℓ-scaled)
  double friction_mu_hat = 0.0;    ///< tool friction the force law estimated while sliding
  std::uint32_t warning_bits = 0;  ///< kWarn* (not faults: the robot keeps going)
  std::uint32_t fault_bits = 0;
  std::uint32_t consecutive_overruns = 0;
  std::uint64_t gains_version = 0;  ///< mailbox version the cycle ran with (1 = vehicle-file gains)
  /// The gains the law ran with this cycle, read back from the controller's
  /// own configuration (kGainFields order; NaN: the controller has none).
  gains::GainValues gains_applied{};
  std::uint64_t ring_dropped = 0;  ///< samples dropped (ring full) before this one
  std::uint64_t overruns = 0;
  std::uint64_t skipped_periods = 0;
  std::uint64_t rt_allocations = 0;  ///< in the RT section since start
  std::uint64_t rt_locks = 0;
  std::array<std::int32_t, rt::kPhaseCount> phase_ns{};  ///< indexed by rt::Phase
};
static_assert(std::is_trivially_copyable_v<TelemetrySample>);

/// Counters the RT thread updates every cycle (single writer, relaxed).
struct RtStatus {
  std::atomic<std::uint64_t> cycles{0};
  std::atomic<std::uint64_t> overruns{0};
  std::atomic<std::uint64_t> max_consecutive_overruns{0};
  std::atomic<std::uint64_t> rt_allocations{0};
  std::atomic<std::uint64_t> rt_locks{0};
  std::atomic<std::uint64_t> gains_version{0};
  std::atomic<std::uint32_t> fault_bits{0};
  std::atomic<std::uint32_t> running{0};  ///< 1 while the loop runs
};

/// tandem-rt's answer to a team task (its main thread, after parsing it again).
struct TeamResult {
  std::uint64_t request_seq = 0;
  std::int32_t accepted = 0;       ///< 1: handed to the RT thread; 0: refused
  std::array<char, 240> detail{};  ///< NUL-terminated
};
static_assert(std::is_trivially_copyable_v<TeamResult>);

/// tandem-side maps all of it read-only but the ring's consumer index (its
/// own page): it cannot write tandem-rt's timing, status or bin widths.
struct TelemetryRegion {
  rt::SpscRing<TelemetrySample, kTelemetryCapacity, rt::kPageSize> ring;
  rt::PhaseStats timing;
  RtStatus status;
  /// tandem-rt's main thread -> tandem-side: the answer to the last team task.
  rt::SeqlockMailbox<TeamResult> team_result;
};

/// One complete gain set as tandem-side validated it.
struct GainsMessage {
  std::uint64_t request_seq = 0;  ///< tandem-side's request number (for the ack)
  gains::GainValues values{};     ///< indexed like gains::kGainFields
};
static_assert(std::is_trivially_copyable_v<GainsMessage>);

/// A team file's text in one message (tandem-side -> tandem-rt's main thread).
inline constexpr std::size_t kTeamTomlCapacity = 16384;

/// A team task tandem-side validated (issue 15): the team file's text, which
/// tandem-rt's main thread parses again and hands to the RT thread between
/// cycles. op: 1 run, 2 stop. Not read by the RT thread itself.
struct TeamMessage {
  std::uint64_t request_seq = 0;
  std::int32_t op = 0;
  std::int32_t grasp = -1;
  double start_clock_s = 0.0;  ///< the common start on the team clock, s
  std::uint32_t toml_len = 0;
  std::array<char, kTeamTomlCapacity> toml{};
};
static_assert(std::is_trivially_copyable_v<TeamMessage>);

/// Why tandem-side asks the loop to stop (GainsRegion::stop_request).
enum StopRequest : std::uint32_t {
  kStopNone = 0,
  kStopTeamFault = 1,    ///< a vehicle of this one's team raised a fault (its TANDEM_<V>_FAULT)
  kStopTeamCommand = 2,  ///< tandem-team stop
};

struct GainsRegion {
  rt::SeqlockMailbox<GainsMessage> mailbox;
  /// Side -> RT: a StopRequest, read once per cycle by the RT thread
  /// (kFaultTeamStop, the safe state). Written once; never cleared.
  std::atomic<std::uint32_t> stop_request{kStopNone};
  /// Side -> tandem-rt's main thread (never the RT thread): a team task.
  rt::SeqlockMailbox<TeamMessage> team;
};

// 3: gains_applied; 4: any joint count (n_joints, kMaxJoints arrays); 5: team_result; 6: the ring's
// consumer index on its own page
inline constexpr rt::ShmLayout kTelemetryLayout{"tandem.telemetry", 7, sizeof(TelemetryRegion)};
// 2: coop_kf removed; 3: stop_request; 4: team
inline constexpr rt::ShmLayout kGainsLayout{"tandem.gains", 4, sizeof(GainsRegion)};

[[nodiscard]] inline std::string telemetry_shm_name(const std::string& vehicle) {
  return std::string("/tandem-").append(vehicle).append("-telemetry");
}
[[nodiscard]] inline std::string gains_shm_name(const std::string& vehicle) {
  return std::string("/tandem-").append(vehicle).append("-gains");
}

}  // namespace tandem::shm
