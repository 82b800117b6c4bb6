// The holonomic base's drive (BaseDrive, drivers/motor/cst_drive.hpp): its
// three odometry TPDOs, EMCY and heartbeats in any order and content, between
// cycle starts, enable/disable, fault-reset requests and wrench commands.
// Checked: node_checks.hpp (own frames only, the controlword rules),
// odometry() finite and within what its raw objects can carry, and each
// wrench component encoded as round(value / unit) saturated to int16, never
// of the other sign than the command, 0 for NaN/inf (check_component).
// Input: [node id u8] then records [op u8 (formats.hpp)] (+ a frame record
// (tests/fuzz/can_input.hpp) for the frame ops, + 3 f64 for a command, + u16 ms for a time step).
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

void check_odometry(const BaseDrive& d) {
  using namespace base_units;
  const PlanarOdometry o = d.odometry();
  constexpr double kI32 = 2147483648.0, kI16 = 32768.0;  // |raw| bounds of the objects
  FUZZ_CHECK(std::fabs(o.x_m) <= kI32 * kPositionPerCount_m &&
             std::fabs(o.y_m) <= kI32 * kPositionPerCount_m);
  FUZZ_CHECK(std::fabs(o.theta_rad) <= kI32 * kAnglePerCount_rad);
  FUZZ_CHECK(std::fabs(o.vx_m_s) <= kI16 * kVelocityPerCount_m_s &&
             std::fabs(o.vy_m_s) <= kI16 * kVelocityPerCount_m_s);
  FUZZ_CHECK(std::fabs(o.wz_rad_s) <= kI16 * kRatePerCount_rad_s);
}

// One wrench component as sent: 0 for NaN/inf, never the other sign than
// the command, round(value / unit) saturated to int16 as pdo.hpp promises
// (a quotient that overflows a double may give 0 instead, the safe side).
void check_component(std::int64_t sent, double value, double per_count) {
  if (!std::isfinite(value)) {
    FUZZ_CHECK(sent == 0);
    return;
  }
  FUZZ_CHECK(!(value > 0.0 && sent < 0) && !(value < 0.0 && sent > 0));
  const double counts = value / per_count;
  if (!std::isfinite(counts)) return;
  if (counts >= 32767.0) {
    FUZZ_CHECK(sent == 32767);
  } else if (counts <= -32768.0) {
    FUZZ_CHECK(sent == -32768);
  } else {
    FUZZ_CHECK(sent == std::llround(counts));
  }
}

void check_wrench(const BaseDrive& d, const CanFrame& cmd, const PlanarWrench& w) {
  using namespace base_units;
  PdoValues sent;
  FUZZ_CHECK(decode_pdo(d.node().config().rpdo, cmd, sent));
  check_component(sent[PdoObject::kBaseForceX], w.force_x_N, kForcePerCount_N);
  check_component(sent[PdoObject::kBaseForceY], w.force_y_N, kForcePerCount_N);
  check_component(sent[PdoObject::kBaseMomentZ], w.moment_z_Nm, kMomentPerCount_Nm);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const auto node_id = static_cast<std::uint8_t>(1U + in.u8() % 127U);  // the vehicle file's range
  const Cia402NodeConfig config = default_base_drive_config(node_id);
  BaseDrive drive(config);
  const tandem::fuzz::NodeIds ids = tandem::fuzz::node_ids(config);
  const std::span<const std::uint32_t> id_span(ids.ids.data(), ids.count);

  std::int64_t now_ns = 1'000'000'000;
  bool enabled = false;
  bool reset_requested = false;
  while (!in.empty()) {
    switch (in.u8() % kNodeOps) {
      case kNodeFrame:
      case kNodeFrameToo:
      case kNodeFrameAgain: {
        const CanFrame f = tandem::fuzz::read_frame(in, id_span);
        if (drive.node().on_frame(f, now_ns)) FUZZ_CHECK(tandem::fuzz::is_own_frame(config, f));
        check_odometry(drive);
        break;
      }
      case kNodeBeginCycle:
        drive.node().begin_cycle();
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
        PlanarWrench w;
        w.force_x_N = in.f64();
        w.force_y_N = in.f64();
        w.moment_z_Nm = in.f64();
        const CanFrame cmd = drive.command(w);
        tandem::fuzz::check_command(drive.node(), enabled, cmd, reset_requested);
        check_wrench(drive, cmd, w);
        break;
      }
      case kNodeTime:
        now_ns += std::int64_t{in.u16()} * 1'000'000;  // up to 65 s on, monotonic
        (void)drive.node().heartbeat_expired(now_ns);
        break;
      default:
        break;
    }
  }
  return 0;
}
