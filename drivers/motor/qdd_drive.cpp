#include "drivers/motor/qdd_drive.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "drivers/motor/moteus_codec.hpp"
#include "drivers/motor/odrive_codec.hpp"

namespace tandem::drivers {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::uint8_t kFreshReply = 1;    ///< MIT, moteus: the reply; ODrive: encoder estimates
constexpr std::uint8_t kFreshTorques = 2;  ///< ODrive: Get_Torques
/// ODrive: cycles between two requests of an axis state (closed loop to
/// enable, idle to disable) while the heartbeat does not confirm it: the
/// first goes at once, the request takes effect within a few ms, and the
/// bus-load proof counts one in this many cycles.
constexpr std::uint32_t kOdriveRequestEvery = 10;

double clamp_torque(double tau_actuator_Nm, double limit_Nm) noexcept {
  if (!std::isfinite(tau_actuator_Nm)) return 0.0;
  return std::clamp(tau_actuator_Nm, -limit_Nm, limit_Nm);
}
}  // namespace

const char* to_string(QddProtocol p) noexcept {
  switch (p) {
    case QddProtocol::kMit:
      return "mit";
    case QddProtocol::kMoteus:
      return "moteus";
    case QddProtocol::kOdrive:
      return "odrive";
  }
  return "?";
}

const char* to_string(QddState s) noexcept {
  switch (s) {
    case QddState::kUnknown:
      return "unknown";
    case QddState::kDisabled:
      return "disabled";
    case QddState::kEnabling:
      return "enabling";
    case QddState::kEnabled:
      return "enabled";
    case QddState::kOther:
      return "other mode";
  }
  return "?";
}

std::size_t qdd_cycle_frames(const QddConfig& c, double cycle_s, std::span<QddFrameSpec> out) noexcept {
  std::size_t n = 0;
  const auto add = [&](const char* name, const CanFrame& f, double per_cycle) {
    if (n < out.size()) out[n++] = {name, f.id, f.len, f.fd, f.extended, per_cycle};
  };
  switch (c.protocol) {
    case QddProtocol::kMit: {
      add("cmd", encode_mit_command(c.id, c.mit, {}), 1.0);
      MitReply r;
      r.drive_id = c.id;
      r.len = c.mit_reply_len;
      add("reply", encode_mit_reply(c.host_id, c.mit, r), 1.0);
      break;
    }
    case QddProtocol::kMoteus: {
      MoteusCommand cmd;
      cmd.run = true;  // the longer of the two (stop writes no torque)
      add("cmd", encode_moteus_command(c.host_id, c.id, cmd), 1.0);
      MoteusState s;
      s.has = MoteusState::kHasMode | MoteusState::kHasPosition | MoteusState::kHasVelocity |
              MoteusState::kHasTorque | MoteusState::kHasFault;
      add("reply", encode_moteus_reply(c.id, c.host_id, s), 1.0);
      break;
    }
    case QddProtocol::kOdrive: {
      // One frame a cycle: the torque, or a mode or state request in its place.
      add("cmd", encode_odrive_set_input_torque(c.id, 0.0), 1.0);
      add("encoder", encode_odrive_encoder_estimates(c.id, {}), 1.0);
      add("torques", encode_odrive_torques(c.id, {}), 1.0);
      if (c.heartbeat_ms > 0) {
        const double share = std::min(1.0, cycle_s / (c.heartbeat_ms * 1e-3));
        add("HB", encode_odrive_heartbeat(c.id, {}), share);
      }
      break;
    }
  }
  return n;
}

std::size_t qdd_rx_ids(const QddConfig& c, std::span<QddRxId> out) noexcept {
  std::size_t n = 0;
  const auto add = [&](std::uint32_t id, bool extended) {
    if (n < out.size()) out[n++] = {id, extended};
  };
  switch (c.protocol) {
    case QddProtocol::kMit:
      add(c.host_id, false);
      break;
    case QddProtocol::kMoteus: {
      const std::uint32_t reply = moteus_reply_id(c.id, c.host_id);
      if (reply <= 0x7FFU) add(reply, false);
      add(reply, true);
      break;
    }
    case QddProtocol::kOdrive:
      for (std::uint8_t cmd : {odrive_cmd::kHeartbeat, odrive_cmd::kEncoderEstimates, odrive_cmd::kTorques,
                               odrive_cmd::kGetError})
        add(odrive_id(c.id, cmd), false);
      break;
  }
  return n;
}

void QddDrive::fresh(std::uint8_t bit, std::int64_t now_ns) noexcept {
  fresh_ |= bit;
  last_feedback_ns_ = now_ns;
}

void QddDrive::on_state(QddState s) noexcept {
  if (want_enabled_ && s == QddState::kEnabled) reached_enabled_ = true;
  // A fault is reported as a fault, not also as a drop-out.
  if (want_enabled_ && reached_enabled_ && s != QddState::kEnabled && !fault_seen_) dropped_out_ = true;
  state_ = s;
}

bool QddDrive::feedback_complete() const noexcept {
  const std::uint8_t need =
      config_.protocol == QddProtocol::kOdrive ? (kFreshReply | kFreshTorques) : kFreshReply;
  return (fresh_ & need) == need;
}

bool QddDrive::heartbeat_expired(std::int64_t now_ns) const noexcept {
  if (config_.protocol != QddProtocol::kOdrive || config_.heartbeat_timeout_ns <= 0 || watch_since_ns_ == 0)
    return false;
  const std::int64_t since =
      heartbeat_seen_ ? std::max(last_heartbeat_ns_, watch_since_ns_) : watch_since_ns_;
  return now_ns - since > config_.heartbeat_timeout_ns;
}

bool QddDrive::on_frame(const CanFrame& f, std::int64_t now_ns) noexcept {
  if (f.error) return false;
  switch (config_.protocol) {
    case QddProtocol::kMit:
      return on_mit(f, now_ns);
    case QddProtocol::kMoteus:
      return on_moteus(f, now_ns);
    case QddProtocol::kOdrive:
      return on_odrive(f, now_ns);
  }
  return false;
}

bool QddDrive::on_mit(const CanFrame& f, std::int64_t now_ns) noexcept {
  if (f.extended || f.id != config_.host_id) return false;
  MitReply r;
  if (!decode_mit_reply(f, config_.mit, r) || r.drive_id != config_.id) return false;
  const double g = config_.gear_ratio;
  feedback_.q_rad = r.p_rad / g;
  feedback_.dq_rad_s = r.v_rad_s / g;
  feedback_.tau_Nm = r.t_Nm * g;
  feedback_.has_torque = true;
  if (r.len == 8 && r.error != 0) {
    fault_seen_ = true;
    fault_code_ = r.error;
  }
  // The reply does not say the mode: it answers the oldest frame not yet answered.
  if (mit_pending_count_ > 0) {
    const MitSpecial asked = mit_pending_[0];
    mit_pending_[0] = mit_pending_[1];
    --mit_pending_count_;
    on_state(asked == MitSpecial::kEnterMotorMode ? QddState::kEnabled : QddState::kDisabled);
  }
  fresh(kFreshReply, now_ns);
  return true;
}

bool QddDrive::on_moteus(const CanFrame& f, std::int64_t now_ns) noexcept {
  std::uint8_t servo = 0;
  MoteusState s;
  if (!decode_moteus_reply(f, config_.host_id, servo, s) || servo != config_.id) return false;
  const double g = config_.gear_ratio;
  if ((s.has & MoteusState::kHasPosition) != 0) feedback_.q_rad = s.position_rev * kTwoPi / g;
  if ((s.has & MoteusState::kHasVelocity) != 0) feedback_.dq_rad_s = s.velocity_rev_s * kTwoPi / g;
  feedback_.has_torque = (s.has & MoteusState::kHasTorque) != 0;
  if (feedback_.has_torque) feedback_.tau_Nm = s.torque_Nm * g;
  if ((s.has & MoteusState::kHasMode) != 0) {
    QddState st = QddState::kOther;
    if (s.mode == moteus_mode::kStopped || s.mode == moteus_mode::kFault) st = QddState::kDisabled;
    if (s.mode >= moteus_mode::kPreparingFirst && s.mode <= moteus_mode::kPreparingLast)
      st = QddState::kEnabling;
    if (s.mode == moteus_mode::kPosition) st = QddState::kEnabled;
    if (s.mode == moteus_mode::kFault || s.mode == moteus_mode::kTimeout) {
      fault_seen_ = true;
      fault_code_ = std::uint32_t{s.mode} << 8 | ((s.has & MoteusState::kHasFault) != 0 ? s.fault : 0U);
    }
    on_state(st);
  }
  const std::uint8_t need = MoteusState::kHasPosition | MoteusState::kHasVelocity;
  if ((s.has & need) == need) fresh(kFreshReply, now_ns);
  return true;
}

bool QddDrive::on_odrive(const CanFrame& f, std::int64_t now_ns) noexcept {
  std::uint8_t node = 0, cmd = 0;
  if (!odrive_split_id(f, node, cmd) || node != config_.id) return false;
  const double g = config_.gear_ratio;
  switch (cmd) {
    case odrive_cmd::kHeartbeat: {
      OdriveHeartbeat h;
      if (!decode_odrive_heartbeat(f, h)) return false;
      heartbeat_seen_ = true;
      last_heartbeat_ns_ = now_ns;
      if (h.axis_error != 0) {
        fault_seen_ = true;
        fault_code_ = h.axis_error;
      }
      QddState st = want_enabled_ ? QddState::kEnabling : QddState::kOther;
      if (h.axis_state == odrive_axis_state::kIdle) st = QddState::kDisabled;
      if (h.axis_state == odrive_axis_state::kClosedLoop) st = QddState::kEnabled;
      on_state(st);
      return true;
    }
    case odrive_cmd::kEncoderEstimates: {
      OdriveEncoderEstimates e;
      if (!decode_odrive_encoder_estimates(f, e)) return false;
      feedback_.q_rad = e.pos_rev * kTwoPi / g;
      feedback_.dq_rad_s = e.vel_rev_s * kTwoPi / g;
      fresh(kFreshReply, now_ns);
      return true;
    }
    case odrive_cmd::kTorques: {
      OdriveTorques t;
      if (!decode_odrive_torques(f, t)) return false;
      feedback_.tau_Nm = t.estimate_Nm * g;
      feedback_.has_torque = true;
      fresh(kFreshTorques, now_ns);
      return true;
    }
    case odrive_cmd::kGetError: {
      // Cyclic if error_msg_rate_ms is set in the drive, else never: the
      // heartbeat's axis error is the one tandem relies on.
      OdriveError e;
      if (!decode_odrive_error(f, e)) return false;
      if (e.active_errors != 0 || e.disarm_reason != 0) {
        fault_seen_ = true;
        fault_code_ = e.active_errors != 0 ? e.active_errors : e.disarm_reason;
      }
      return true;
    }
    default:
      return false;  // the node's other messages
  }
}

void QddDrive::mit_sent(MitSpecial asked) noexcept {
  if (mit_pending_count_ == mit_pending_.size()) {  // the oldest lost its reply
    mit_pending_[0] = mit_pending_[1];
    --mit_pending_count_;
  }
  mit_pending_[mit_pending_count_++] = asked;
}

std::size_t QddDrive::command(double tau_joint_Nm, std::span<CanFrame> out) noexcept {
  if (out.empty()) return 0;
  const double tau_Nm =
      want_enabled_ ? clamp_torque(tau_joint_Nm / config_.gear_ratio, config_.torque_limit_Nm) : 0.0;
  switch (config_.protocol) {
    case QddProtocol::kMit: {
      if (!want_enabled_) {
        mit_sent(MitSpecial::kExitMotorMode);
        out[0] = encode_mit_special(config_.id, MitSpecial::kExitMotorMode);
      } else if (state_ != QddState::kEnabled) {
        mit_sent(MitSpecial::kEnterMotorMode);
        out[0] = encode_mit_special(config_.id, MitSpecial::kEnterMotorMode);
      } else {
        mit_sent(MitSpecial::kEnterMotorMode);
        MitCommand c;
        c.p_rad = feedback_.q_rad * config_.gear_ratio;  // kp = 0: only the damping acts
        c.kd_Nms_rad = config_.mit_kd_Nms_rad;
        c.t_Nm = tau_Nm;
        out[0] = encode_mit_command(config_.id, config_.mit, c);
      }
      return 1;
    }
    case QddProtocol::kMoteus: {
      MoteusCommand c;
      c.run = want_enabled_;
      c.ff_torque_Nm = tau_Nm;
      c.watchdog_s = config_.watchdog_s;
      out[0] = encode_moteus_command(config_.host_id, config_.id, c);
      return 1;
    }
    case QddProtocol::kOdrive: {
      // One frame a cycle, so that a cycle's load is what the proof counts:
      // the torque, or, while a state change is pending, the request in
      // its place (the torque is 0 then: the robot is not ready, or it is
      // being disabled). Enabling sends the controller mode first and the
      // closed-loop request the next cycle: a mode frame lost or sent
      // while the drive booted is sent again with every request.
      ++odrive_request_age_;
      const bool enabling =
          want_enabled_ && !reached_enabled_ && !fault_seen_ && state_ != QddState::kEnabled;
      const bool disabling = !want_enabled_ && state_ != QddState::kDisabled;
      if (enabling && odrive_request_age_ >= kOdriveRequestEvery) {
        out[0] = encode_odrive_set_controller_mode(config_.id, kOdriveControlTorque, kOdriveInputPassthrough);
        odrive_request_age_ = 0;
      } else if (enabling && odrive_request_age_ == 1) {
        // Never again once it was enabled: a drive that left closed loop is
        // a drop-out or a fault, which the safe stop answers, not a re-arm.
        out[0] = encode_odrive_set_axis_state(config_.id, odrive_axis_state::kClosedLoop);
      } else if (disabling && odrive_request_age_ >= kOdriveRequestEvery) {
        out[0] = encode_odrive_set_axis_state(config_.id, odrive_axis_state::kIdle);
        odrive_request_age_ = 0;
      } else {
        out[0] = encode_odrive_set_input_torque(config_.id, tau_Nm);
      }
      return 1;
    }
  }
  return 0;
}

std::size_t QddDrive::startup_frames(std::span<CanFrame> out) const noexcept {
  if (config_.protocol != QddProtocol::kOdrive || out.empty()) return 0;
  out[0] = encode_odrive_set_controller_mode(config_.id, kOdriveControlTorque, kOdriveInputPassthrough);
  return 1;
}

CanFrame QddDrive::stop_frame() const noexcept {
  switch (config_.protocol) {
    case QddProtocol::kMit:
      return encode_mit_special(config_.id, MitSpecial::kExitMotorMode);
    case QddProtocol::kMoteus: {
      MoteusCommand c;
      c.run = false;
      return encode_moteus_command(config_.host_id, config_.id, c);
    }
    case QddProtocol::kOdrive:
      return encode_odrive_set_axis_state(config_.id, odrive_axis_state::kIdle);
  }
  return {};
}

}  // namespace tandem::drivers
