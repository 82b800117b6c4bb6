#include "drivers/can/frame_names.hpp"

#include <cstdarg>
#include <cstdio>

#include "drivers/motor/canopen.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "drivers/motor/moteus_codec.hpp"
#include "drivers/motor/odrive_codec.hpp"

namespace tandem::drivers {
namespace {

__attribute__((format(printf, 1, 2))) std::string fmt(const char* format, ...) {
  char buf[200];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}
unsigned u(unsigned v) {
  return v;
}

std::string describe_mit(const QddConfig& q, const CanFrame& f) {
  if (!f.extended && f.id == q.id) {
    switch (mit_special(f)) {
      case MitSpecial::kEnterMotorMode:
        return "mit enter-motor-mode";
      case MitSpecial::kExitMotorMode:
        return "mit exit-motor-mode";
      case MitSpecial::kSetZero:
        return "mit set-zero";
      case MitSpecial::kNone:
        break;
    }
    MitCommand c;
    if (decode_mit_command(f, q.mit, c))
      return fmt("mit command p=%.4f rad v=%.3f rad/s kp=%.2f kd=%.3f t=%.3f N m", c.p_rad, c.v_rad_s,
                 c.kp_Nm_rad, c.kd_Nms_rad, c.t_Nm);
    return "";
  }
  MitReply r;
  if (!f.extended && f.id == q.host_id && decode_mit_reply(f, q.mit, r) && r.drive_id == q.id) {
    std::string s = fmt("mit reply p=%.4f rad v=%.3f rad/s t=%.3f N m", r.p_rad, r.v_rad_s, r.t_Nm);
    if (r.len == 8) s += fmt(" temp=%u C error=%u", u(r.extra6), u(r.error));
    return s;
  }
  return "";
}

std::string describe_moteus(const QddConfig& q, const CanFrame& f) {
  MoteusRequest r;
  if (f.extended && (f.id & 0x7FU) == q.id && (f.id & 0x80U) == 0 && decode_moteus_request(f, r) &&
      (r.writes_mode || r.reads != 0)) {
    std::string s = fmt("moteus command from %u", u(r.source));
    if (r.writes_mode) s += fmt(" mode=%u", u(r.mode));
    if (r.writes_ff_torque)
      s += fmt(" torque=%.3f N m kp_scale=%.2f kd_scale=%.2f", r.ff_torque_Nm, r.kp_scale, r.kd_scale);
    if (r.writes_watchdog) s += fmt(" watchdog=%.3f s", r.watchdog_s);
    if (r.reply) s += " (reply requested)";
    return s;
  }
  std::uint8_t servo = 0;
  MoteusState st;
  if (decode_moteus_reply(f, q.host_id, servo, st) && servo == q.id) {
    std::string s = "moteus reply";
    if ((st.has & MoteusState::kHasMode) != 0) s += fmt(" mode=%u", u(st.mode));
    if ((st.has & MoteusState::kHasPosition) != 0) s += fmt(" pos=%.5f rev", st.position_rev);
    if ((st.has & MoteusState::kHasVelocity) != 0) s += fmt(" vel=%.4f rev/s", st.velocity_rev_s);
    if ((st.has & MoteusState::kHasTorque) != 0) s += fmt(" torque=%.3f N m", st.torque_Nm);
    if ((st.has & MoteusState::kHasFault) != 0) s += fmt(" fault=%u", u(st.fault));
    return s;
  }
  return "";
}

std::string describe_odrive(const QddConfig& q, const CanFrame& f) {
  std::uint8_t node = 0, cmd = 0;
  if (!odrive_split_id(f, node, cmd) || node != q.id) return "";
  std::uint32_t a = 0, b = 0;
  double t = 0;
  OdriveHeartbeat h;
  OdriveEncoderEstimates e;
  OdriveTorques tq;
  switch (cmd) {
    case odrive_cmd::kHeartbeat:
      if (decode_odrive_heartbeat(f, h))
        return fmt("odrive heartbeat axis_state=%u axis_error=0x%08X", u(h.axis_state), u(h.axis_error));
      break;
    case odrive_cmd::kEncoderEstimates:
      if (decode_odrive_encoder_estimates(f, e))
        return fmt("odrive encoder pos=%.5f rev vel=%.4f rev/s", e.pos_rev, e.vel_rev_s);
      break;
    case odrive_cmd::kTorques:
      if (decode_odrive_torques(f, tq))
        return fmt("odrive torques target=%.3f N m estimate=%.3f N m", tq.target_Nm, tq.estimate_Nm);
      break;
    case odrive_cmd::kSetInputTorque:
      if (decode_odrive_set_input_torque(f, t)) return fmt("odrive set_input_torque %.3f N m", t);
      break;
    case odrive_cmd::kSetAxisState:
      if (decode_odrive_set_axis_state(f, a)) return fmt("odrive set_axis_state %u", u(a));
      break;
    case odrive_cmd::kSetControllerMode:
      if (decode_odrive_set_controller_mode(f, a, b))
        return fmt("odrive set_controller_mode control=%u input=%u", u(a), u(b));
      break;
    case odrive_cmd::kGetError: {
      OdriveError er;
      if (decode_odrive_error(f, er))
        return fmt("odrive error active=0x%08X disarm_reason=0x%08X", u(er.active_errors),
                   u(er.disarm_reason));
      break;
    }
    case odrive_cmd::kClearErrors:
      return "odrive clear_errors";
    case odrive_cmd::kEstop:
      return "odrive estop";
    default:
      return "odrive cmd " + std::to_string(cmd);
  }
  return "";
}

std::string describe_cia402(const NodeConfig& n, const CanFrame& f) {
  if (f.extended) return "";
  if (f.id == n.pdo.rpdo.cob_id) return "RPDO";
  for (std::uint8_t i = 0; i < n.pdo.tpdo_count; ++i)
    if (f.id == n.pdo.tpdo[i].cob_id) return "TPDO" + std::to_string(i + 1);
  if (f.id == kHeartbeatBase + n.node_id) return "heartbeat";
  if (f.id == kEmcyBase + n.node_id) return "EMCY";
  if (f.id == kSdoTxBase + n.node_id) return "SDO response";
  if (f.id == kSdoRxBase + n.node_id) return "SDO request";
  return "";
}

}  // namespace

std::string describe_frame(const BusLayout& layout, const BusConfig& bus, const CanFrame& f) {
  if (f.error) return "error frame";
  if (!f.extended && f.id == bus.sync_cob_id && f.len == 0) return "SYNC";
  if (!f.extended && f.id == kNmtCobId && has_canopen_nodes(layout, bus)) return "NMT";
  for (const std::string& name : bus.nodes) {
    const NodeConfig* n = layout.node(name);
    if (n == nullptr) continue;
    std::string what;
    if (n->kind == NodeKind::kQdd) {
      switch (n->qdd.protocol) {
        case QddProtocol::kMit:
          what = describe_mit(n->qdd, f);
          break;
        case QddProtocol::kMoteus:
          what = describe_moteus(n->qdd, f);
          break;
        case QddProtocol::kOdrive:
          what = describe_odrive(n->qdd, f);
          break;
      }
    } else if (n->kind == NodeKind::kFtSensor) {
      if (!f.extended && f.id == n->ft.cob_id_a) what = "F/T sample A (forces)";
      if (!f.extended && f.id == n->ft.cob_id_b) what = "F/T sample B (torques)";
      if (!f.extended && f.id == n->ft.cob_id_command) what = "F/T command";
    } else {
      what = describe_cia402(*n, f);
    }
    if (!what.empty()) return name + " " + what;
  }
  return "";
}

}  // namespace tandem::drivers
