// One QDD arm drive's controller side (QddDrive, drivers/motor/qdd_drive.hpp)
// of any protocol, on any frames between cycle starts, enable toggles,
// commands and time steps: what the cycle path does with what a bus brings.
// Checked: it takes only frames its protocol's decoders accept from its own
// drive; the feedback is always finite; a fault and a drop-out stay
// latched; a command is 1 or 2 frames, never a non-finite or out-of-limit
// torque, and while disabled it carries no torque (MIT: exit-motor-mode;
// moteus: mode 0 and no torque write; ODrive: torque 0); the heartbeat
// consumer fires exactly when its rule says (ODrive) and never otherwise.
// ODrive: the torque frame or, in its place, a mode or state request that
// matches what is wanted.
// Input: [protocol u8] [id u8] [host u8] [gear f64] [limit f64] [flags u8]
//        then records [op u8 (formats.hpp NodeOp)] (+ a frame record, tests/fuzz/can_input.hpp).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "drivers/motor/moteus_codec.hpp"
#include "drivers/motor/odrive_codec.hpp"
#include "drivers/motor/qdd_drive.hpp"
#include "tests/fuzz/can_input.hpp"
#include "tests/fuzz/formats.hpp"

namespace {

using namespace tandem::drivers;
using namespace tandem::fuzz;

QddConfig read_config(FuzzInput& in) {
  QddConfig c;
  c.protocol = static_cast<QddProtocol>(in.u8() % 3U);
  const std::uint8_t id = in.u8();
  const std::uint8_t host = in.u8();
  c.host_id = static_cast<std::uint8_t>(host % 128U);
  switch (c.protocol) {
    case QddProtocol::kMit:
      c.id = static_cast<std::uint8_t>(1U + id % 127U);
      if (c.id == c.host_id) c.host_id = static_cast<std::uint8_t>((c.id + 1U) % 128U);  // validate_layout
      break;
    case QddProtocol::kMoteus:
      c.id = static_cast<std::uint8_t>(1U + id % 126U);
      break;
    case QddProtocol::kOdrive:
      c.id = static_cast<std::uint8_t>(id % 64U);
      break;
  }
  c.gear_ratio = in_range(in.f64(), 1e-3, 1e4, 1.0);
  c.torque_limit_Nm = in_range(in.f64(), 1e-3, 1e4, 18.0);
  c.mit.t_max_Nm = std::fmax(c.mit.t_max_Nm, c.torque_limit_Nm);  // validate_layout: limit <= t_max
  const std::uint8_t flags = in.u8();
  if ((flags & 0x01U) != 0) c.heartbeat_timeout_ns = 0;
  c.mit_reply_len = static_cast<std::uint8_t>(6U + flags / 2U % 3U);
  return c;
}

std::array<std::uint32_t, 6> ids_of(const QddConfig& c) {
  switch (c.protocol) {
    case QddProtocol::kMit:
      return {c.host_id, c.id, c.host_id, c.host_id, 0, 0x080};
    case QddProtocol::kMoteus:
      return {moteus_reply_id(c.id, c.host_id),
              moteus_reply_id(c.id, c.host_id) | 0x10000U,
              moteus_request_id(c.host_id, c.id, true),
              moteus_reply_id(c.id, c.host_id),
              0x100,
              0x080};
    case QddProtocol::kOdrive:
      return {odrive_id(c.id, odrive_cmd::kHeartbeat),
              odrive_id(c.id, odrive_cmd::kEncoderEstimates),
              odrive_id(c.id, odrive_cmd::kTorques),
              odrive_id(c.id, odrive_cmd::kGetError),
              odrive_id(static_cast<std::uint8_t>(c.id + 1U), odrive_cmd::kHeartbeat),
              0x080};
  }
  return {};
}

void check_command(const QddDrive& d, bool enabled, std::size_t n, const std::array<CanFrame, 4>& out) {
  FUZZ_CHECK(n == kQddMaxFramesPerCycle);
  const QddConfig& c = d.config();
  const double limit = c.torque_limit_Nm;
  switch (c.protocol) {
    case QddProtocol::kMit: {
      FUZZ_CHECK(n == 1 && out[0].id == c.id && out[0].len == 8);
      const MitSpecial s = mit_special(out[0]);
      if (!enabled) FUZZ_CHECK(s == MitSpecial::kExitMotorMode);
      MitCommand m;
      if (decode_mit_command(out[0], c.mit, m)) {
        FUZZ_CHECK(enabled && std::isfinite(m.t_Nm));
        // One 12-bit quantum beyond the limit at most (the codec truncates toward the range's bottom).
        FUZZ_CHECK(std::fabs(m.t_Nm) <= limit + 2.0 * c.mit.t_max_Nm / 4095.0 + 1e-9);
        FUZZ_CHECK(m.kp_Nm_rad == 0.0);  // pure torque (kd: the vehicle file's damping)
      }
      break;
    }
    case QddProtocol::kMoteus: {
      FUZZ_CHECK(n == 1);
      MoteusRequest r;
      FUZZ_CHECK(decode_moteus_request(out[0], r) && r.dest == c.id && r.writes_mode && r.reply);
      FUZZ_CHECK(r.mode == (enabled ? moteus_mode::kPosition : moteus_mode::kStopped));
      FUZZ_CHECK(r.writes_ff_torque == enabled);
      if (enabled) {
        FUZZ_CHECK(std::isfinite(r.ff_torque_Nm) && std::fabs(r.ff_torque_Nm) <= limit + 0.005 + 1e-9);
        FUZZ_CHECK(r.kp_scale == 0.0 && r.kd_scale == 0.0 && r.writes_watchdog && r.watchdog_s > 0.0);
      }
      break;
    }
    case QddProtocol::kOdrive: {
      // The torque, or a request in its place.
      double t = 1.0;
      std::uint32_t state = 0, control = 0, input = 0;
      if (decode_odrive_set_input_torque(out[0], t)) {
        FUZZ_CHECK(std::isfinite(t));
        FUZZ_CHECK(enabled ? std::fabs(t) <= limit * (1.0 + 1e-6) : t == 0.0);
      } else if (decode_odrive_set_axis_state(out[0], state)) {
        FUZZ_CHECK(state == (enabled ? odrive_axis_state::kClosedLoop : odrive_axis_state::kIdle));
      } else {
        FUZZ_CHECK(enabled && decode_odrive_set_controller_mode(out[0], control, input));
        FUZZ_CHECK(control == kOdriveControlTorque && input == kOdriveInputPassthrough);
      }
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const QddConfig config = read_config(in);
  QddDrive drive(config);
  const std::array<std::uint32_t, 6> ids = ids_of(config);
  std::int64_t now_ns = 1'000'000'000;
  std::int64_t heartbeat_ref_ns = now_ns;
  drive.start_watch(now_ns);
  bool enabled = false, fault = false, dropped = false;
  while (!in.empty()) {
    switch (in.u8() % kNodeOps) {
      case kNodeFrame:
      case kNodeFrameToo:
      case kNodeFrameAgain: {
        const CanFrame f = read_frame(in, ids);
        if (drive.on_frame(f, now_ns)) {
          FUZZ_CHECK(!f.error);
          std::uint8_t node = 0, cmd = 0;
          if (config.protocol == QddProtocol::kOdrive) {
            FUZZ_CHECK(odrive_split_id(f, node, cmd) && node == config.id);
            if (cmd == odrive_cmd::kHeartbeat) heartbeat_ref_ns = std::max(now_ns, heartbeat_ref_ns);
          } else if (config.protocol == QddProtocol::kMit) {
            MitReply r;
            FUZZ_CHECK(decode_mit_reply(f, config.mit, r) && r.drive_id == config.id &&
                       f.id == config.host_id);
          } else {
            std::uint8_t servo = 0;
            MoteusState s;
            FUZZ_CHECK(decode_moteus_reply(f, config.host_id, servo, s) && servo == config.id);
          }
        }
        const JointFeedback fb = drive.feedback();
        FUZZ_CHECK(std::isfinite(fb.q_rad) && std::isfinite(fb.dq_rad_s) && std::isfinite(fb.tau_Nm));
        FUZZ_CHECK(!fault || drive.fault_seen());
        FUZZ_CHECK(!dropped || drive.dropped_out());
        fault = drive.fault_seen();
        dropped = drive.dropped_out();
        break;
      }
      case kNodeBeginCycle:
        drive.begin_cycle();
        FUZZ_CHECK(!drive.any_feedback() && !drive.feedback_complete());
        break;
      case kNodeToggleEnable:
        enabled = !enabled;
        drive.set_enabled(enabled);
        break;
      case kNodeCommand: {
        std::array<CanFrame, 4> out{};
        const std::size_t n = drive.command(in.f64(), std::span(out).first<kQddMaxFramesPerCycle>());
        check_command(drive, enabled, n, out);
        break;
      }
      case kNodeTime: {
        now_ns += std::int64_t{in.u16()} * 1'000'000;
        const bool expected = config.protocol == QddProtocol::kOdrive && config.heartbeat_timeout_ns > 0 &&
                              now_ns - heartbeat_ref_ns > config.heartbeat_timeout_ns;
        FUZZ_CHECK(drive.heartbeat_expired(now_ns) == expected);
        break;
      }
      default:
        break;
    }
  }
  return 0;
}
