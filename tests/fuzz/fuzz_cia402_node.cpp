// One arm joint drive (CstDrive around a Cia402Node, drivers/motor/) on the
// cycle: its TPDOs, EMCY and heartbeats (and other frames) arrive in any
// order and content, between cycle starts, enable/disable, fault-reset
// requests and torque commands. Checked: node_checks.hpp (own frames only,
// the controlword rules), feedback in joint units always finite, the torque
// target never of the other sign than the command, 0 for NaN/inf, saturated
// to int16 beyond it,
// the heartbeat consumer expired exactly when no own heartbeat came for
// longer than its time since the watch started.
// Input: [node id u8] [flags u8] then records [op u8 (formats.hpp)] (+ a frame record
// (tests/fuzz/can_input.hpp) for the frame ops, + f64 for a command, + u16 ms for a time step).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/motor/cst_drive.hpp"
#include "tests/fuzz/can_input.hpp"
#include "tests/fuzz/formats.hpp"
#include "tests/fuzz/node_checks.hpp"

namespace {

using namespace tandem::drivers;
using namespace tandem::fuzz;

// A PUMA 560 shoulder drive of config/robot_types/xr4000_puma560.toml.
constexpr DriveScaling kScaling{
    .counts_per_rev = 4096.0, .gear_ratio = 62.61, .torque_constant_Nm_A = 0.2, .rated_torque_Nm = 1.5589};

void check_feedback(const CstDrive& d) {
  const JointFeedback fb = d.feedback();
  FUZZ_CHECK(std::isfinite(fb.q_rad) && std::isfinite(fb.dq_rad_s) && std::isfinite(fb.tau_Nm));
  FUZZ_CHECK(fb.has_torque || fb.tau_Nm == 0.0);
}

void check_torque_target(const CstDrive& d, const CanFrame& cmd, double tau_Nm) {
  PdoValues sent;
  FUZZ_CHECK(decode_pdo(d.node().config().rpdo, cmd, sent));
  const std::int64_t permille = sent[PdoObject::kTargetTorque];
  if (!std::isfinite(tau_Nm)) {
    FUZZ_CHECK(permille == 0);
    return;
  }
  FUZZ_CHECK(!(tau_Nm > 0.0 && permille < 0) && !(tau_Nm < 0.0 && permille > 0));  // never the other way
  // A torque whose per-mille value overflows a double (|tau| > ~1e305 N m)
  // becomes 0, like NaN: the safe side, so only finite ones must saturate.
  const double ideal = tau_Nm / kScaling.gear_ratio / kScaling.rated_torque_Nm * 1000.0;
  if (std::isfinite(ideal) && ideal >= 32767.0) FUZZ_CHECK(permille == 32767);
  if (std::isfinite(ideal) && ideal <= -32768.0) FUZZ_CHECK(permille == -32768);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const auto node_id = static_cast<std::uint8_t>(1U + in.u8() % 127U);  // the vehicle file's range
  const std::uint8_t flags = in.u8();
  Cia402NodeConfig config = default_cst_drive_config(node_id, (flags & 0x01U) != 0);
  if ((flags & 0x02U) != 0) config.heartbeat_timeout_ns = 0;  // consumer off
  CstDrive drive(config, kScaling);
  const tandem::fuzz::NodeIds ids = tandem::fuzz::node_ids(config);
  const std::span<const std::uint32_t> id_span(ids.ids.data(), ids.count);

  std::int64_t now_ns = 1'000'000'000;
  bool enabled = false;
  bool reset_requested = false;
  std::int64_t heartbeat_ref_ns = now_ns;  // the watch start, then the last own heartbeat
  drive.node().start_heartbeat_watch(now_ns);
  while (!in.empty()) {
    switch (in.u8() % kNodeOps) {
      case kNodeFrame:
      case kNodeFrameToo:
      case kNodeFrameAgain: {
        const CanFrame f = tandem::fuzz::read_frame(in, id_span);
        if (drive.node().on_frame(f, now_ns)) {
          FUZZ_CHECK(tandem::fuzz::is_own_frame(config, f));
          if (f.id == kHeartbeatBase + node_id) heartbeat_ref_ns = now_ns;
        }
        check_feedback(drive);
        break;
      }
      case kNodeBeginCycle:
        drive.node().begin_cycle();
        FUZZ_CHECK(!drive.node().any_feedback() && !drive.node().feedback_complete());
        break;
      case kNodeToggleEnable:
        enabled = !enabled;
        drive.node().master().set_enabled(enabled);
        break;
      case kNodeFaultReset:
        drive.node().master().request_fault_reset();
        reset_requested = true;
        break;
      case kNodeCommand: {
        const double tau_Nm = in.f64();
        const CanFrame cmd = drive.command(tau_Nm);
        tandem::fuzz::check_command(drive.node(), enabled, cmd, reset_requested);
        check_torque_target(drive, cmd, tau_Nm);
        break;
      }
      case kNodeTime:
        now_ns += std::int64_t{in.u16()} * 1'000'000;  // up to 65 s on, monotonic
        FUZZ_CHECK(
            drive.node().heartbeat_expired(now_ns) ==
            (config.heartbeat_timeout_ns > 0 && now_ns - heartbeat_ref_ns > config.heartbeat_timeout_ns));
        break;
      default:
        break;
    }
  }
  return 0;
}
