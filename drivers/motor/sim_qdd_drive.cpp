#include "drivers/motor/sim_qdd_drive.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "drivers/motor/moteus_codec.hpp"
#include "drivers/motor/odrive_codec.hpp"

namespace tandem::drivers {
namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// moteus: requests answered in "preparing" (mode 3) after stopped, before position mode.
constexpr std::uint8_t kMoteusPreparingCommands = 2;
constexpr std::uint8_t kMaxOwed = 4;
}  // namespace

bool SimulatedQddDrive::on_frame(const CanFrame& f, std::int64_t now_ns) noexcept {
  if (f.error) return false;
  bool mine = false;
  switch (config_.protocol) {
    case QddProtocol::kMit:
      return on_mit(f, now_ns);  // feeds its watchdog itself: commands only
    case QddProtocol::kMoteus:
      mine = on_moteus(f);
      break;
    case QddProtocol::kOdrive:
      mine = on_odrive(f);
      break;
  }
  if (mine) last_command_ns_ = now_ns;
  return mine;
}

bool SimulatedQddDrive::on_mit(const CanFrame& f, std::int64_t now_ns) noexcept {
  if (f.extended || f.fd || f.id != config_.id || f.len != 8) return false;
  switch (mit_special(f)) {
    case MitSpecial::kEnterMotorMode:
      mit_motor_mode_ = true;
      mit_timed_out_ = false;
      mit_cmd_ = {};
      last_command_ns_ = now_ns;  // the timeout counts from entering motor mode
      break;
    case MitSpecial::kExitMotorMode:
      mit_motor_mode_ = false;
      mit_timed_out_ = false;
      mit_cmd_ = {};
      break;
    case MitSpecial::kSetZero:
      break;  // re-referencing the encoder is not simulated
    case MitSpecial::kNone: {
      MitCommand c;
      // Only a valid command clears the firmware's CAN timeout counter, and
      // resumes control at once after it fired.
      if (mit_motor_mode_ && decode_mit_command(f, config_.mit, c)) {
        mit_cmd_ = c;
        mit_timed_out_ = false;
        last_command_ns_ = now_ns;
      }
      break;
    }
  }
  // The firmware answers every frame it accepts, whatever its mode.
  if (replies_owed_ < kMaxOwed) ++replies_owed_;
  return true;
}

bool SimulatedQddDrive::on_moteus(const CanFrame& f) noexcept {
  MoteusRequest r;
  if (!f.extended || !decode_moteus_request(f, r) || r.dest != config_.id) return false;
  if (r.writes_mode) {
    if (r.mode == moteus_mode::kStopped) {
      moteus_mode_ = moteus_mode::kStopped;  // stop clears a fault or a timeout
      moteus_fault_ = 0;
      moteus_ff_Nm_ = 0.0;
    } else if (r.mode == moteus_mode::kPosition && moteus_mode_ != moteus_mode::kFault &&
               moteus_mode_ != moteus_mode::kTimeout) {
      if (moteus_mode_ == moteus_mode::kStopped) moteus_preparing_ = kMoteusPreparingCommands;
      if (moteus_preparing_ > 0) {
        --moteus_preparing_;
        moteus_mode_ = 3;
      } else {
        moteus_mode_ = moteus_mode::kPosition;
      }
      // Unwritten registers take their per-frame defaults: no torque.
      moteus_ff_Nm_ = r.writes_ff_torque && std::isfinite(r.ff_torque_Nm) ? r.ff_torque_Nm : 0.0;
      moteus_watchdog_s_ = r.writes_watchdog ? r.watchdog_s : 0.0;
    }
  }
  if (r.reply) {
    moteus_reply_to_ = r.source;
    if (replies_owed_ < kMaxOwed) ++replies_owed_;
  }
  return true;
}

bool SimulatedQddDrive::on_odrive(const CanFrame& f) noexcept {
  std::uint8_t node = 0, cmd = 0;
  if (!odrive_split_id(f, node, cmd) || node != config_.id) return false;
  std::uint32_t a = 0, b = 0;
  double t = 0.0;
  switch (cmd) {
    case odrive_cmd::kSetAxisState:
      if (!decode_odrive_set_axis_state(f, a)) break;
      if (a == odrive_axis_state::kIdle) odrive_state_ = odrive_axis_state::kIdle;
      // An axis with an error stays idle until Clear_Errors (0.5 and 0.6 alike).
      if (a == odrive_axis_state::kClosedLoop && odrive_error_ == 0)
        odrive_state_ = odrive_axis_state::kClosedLoop;
      break;
    case odrive_cmd::kSetControllerMode:
      if (decode_odrive_set_controller_mode(f, a, b))
        odrive_torque_mode_ = a == kOdriveControlTorque && b == kOdriveInputPassthrough;
      break;
    case odrive_cmd::kSetInputTorque:
      if (decode_odrive_set_input_torque(f, t)) odrive_input_Nm_ = t;
      break;
    case odrive_cmd::kClearErrors:
      odrive_error_ = 0;
      break;
    case odrive_cmd::kEstop:
      odrive_error_ |= odrive_error::kEstopRequested;
      odrive_state_ = odrive_axis_state::kIdle;
      break;
    default:
      break;
  }
  return true;  // any frame to the node feeds its watchdog (0.5 firmware; assumed on 0.6)
}

QddState SimulatedQddDrive::state() const noexcept {
  switch (config_.protocol) {
    case QddProtocol::kMit:
      return mit_motor_mode_ ? QddState::kEnabled : QddState::kDisabled;
    case QddProtocol::kMoteus:
      if (moteus_mode_ == moteus_mode::kPosition) return QddState::kEnabled;
      if (moteus_mode_ == moteus_mode::kStopped || moteus_mode_ == moteus_mode::kFault)
        return QddState::kDisabled;
      return moteus_mode_ <= moteus_mode::kPreparingLast ? QddState::kEnabling : QddState::kOther;
    case QddProtocol::kOdrive:
      return odrive_state_ == odrive_axis_state::kClosedLoop ? QddState::kEnabled : QddState::kDisabled;
  }
  return QddState::kUnknown;
}

bool SimulatedQddDrive::torque_enabled() const noexcept {
  switch (config_.protocol) {
    case QddProtocol::kMit:
      // After its CAN timeout the firmware zeroes the commands and stays in
      // motor mode: no torque, which the plant's brake model then holds.
      return mit_motor_mode_ && mit_error_ == 0 && !mit_timed_out_;
    case QddProtocol::kMoteus:
      return moteus_mode_ == moteus_mode::kPosition;
    case QddProtocol::kOdrive:
      return odrive_state_ == odrive_axis_state::kClosedLoop && odrive_torque_mode_;
  }
  return false;
}

double SimulatedQddDrive::actuator_torque_Nm() const noexcept {
  const double g = config_.gear_ratio;
  const double theta = q_joint_rad_ * g, omega = dq_joint_rad_s_ * g;
  double tau = 0.0;
  switch (config_.protocol) {
    case QddProtocol::kMit:
      tau = mit_cmd_.t_Nm + mit_cmd_.kp_Nm_rad * (mit_cmd_.p_rad - theta) +
            mit_cmd_.kd_Nms_rad * (mit_cmd_.v_rad_s - omega);
      break;
    case QddProtocol::kMoteus:
      tau = moteus_ff_Nm_;  // kp and kd scale 0: the position loop adds nothing
      break;
    case QddProtocol::kOdrive:
      tau = odrive_input_Nm_;
      break;
  }
  return std::clamp(tau, -config_.torque_limit_Nm, config_.torque_limit_Nm);
}

double SimulatedQddDrive::torque_joint_Nm() const noexcept {
  return torque_enabled() ? actuator_torque_Nm() * config_.gear_ratio : 0.0;
}

bool SimulatedQddDrive::watchdog(std::int64_t now_ns) noexcept {
  if (last_command_ns_ < 0) return false;
  const double since_s = static_cast<double>(now_ns - last_command_ns_) * 1e-9;
  switch (config_.protocol) {
    case QddProtocol::kMit:
      if (!mit_motor_mode_ || mit_timed_out_ || config_.watchdog_s <= 0.0 || since_s < config_.watchdog_s)
        return false;
      mit_cmd_ = {};
      mit_timed_out_ = true;
      return true;
    case QddProtocol::kMoteus: {
      if (moteus_mode_ != moteus_mode::kPosition) return false;
      const double timeout_s = moteus_watchdog_s_ == 0.0 ? kMoteusDefaultTimeout_s : moteus_watchdog_s_;
      if (std::isnan(timeout_s) || since_s < timeout_s) return false;
      moteus_mode_ = moteus_mode::kTimeout;
      moteus_ff_Nm_ = 0.0;
      return true;
    }
    case QddProtocol::kOdrive:
      if (odrive_state_ != odrive_axis_state::kClosedLoop || config_.watchdog_s <= 0.0 ||
          since_s < config_.watchdog_s)
        return false;
      odrive_error_ |= odrive_error::kWatchdogTimerExpired;
      odrive_state_ = odrive_axis_state::kIdle;
      return true;
  }
  return false;
}

void SimulatedQddDrive::raise_fault(std::uint32_t code) noexcept {
  switch (config_.protocol) {
    case QddProtocol::kMit:
      mit_error_ = static_cast<std::uint8_t>(code == 0 ? 1 : code);
      break;
    case QddProtocol::kMoteus:
      moteus_mode_ = moteus_mode::kFault;
      moteus_fault_ = static_cast<std::uint8_t>(code);
      moteus_ff_Nm_ = 0.0;
      break;
    case QddProtocol::kOdrive:
      odrive_error_ |= code == 0 ? 1U : code;
      odrive_state_ = odrive_axis_state::kIdle;
      break;
  }
}

std::size_t SimulatedQddDrive::answer(std::int64_t now_ns, std::span<CanFrame> out) noexcept {
  std::size_t n = 0;
  const double g = config_.gear_ratio;
  const double tau_Nm = torque_enabled() ? actuator_torque_Nm() : 0.0;
  switch (config_.protocol) {
    case QddProtocol::kMit: {
      MitReply r;
      r.drive_id = config_.id;
      r.p_rad = q_joint_rad_ * g;
      r.v_rad_s = dq_joint_rad_s_ * g;
      r.t_Nm = tau_Nm;
      r.len = config_.mit_reply_len;
      r.extra6 = 30;  // temperature, deg C (8-byte form): no thermal model
      r.error = mit_error_;
      for (; replies_owed_ > 0 && n < out.size(); --replies_owed_)
        out[n++] = encode_mit_reply(config_.host_id, config_.mit, r);
      break;
    }
    case QddProtocol::kMoteus: {
      MoteusState s;
      s.has = MoteusState::kHasMode | MoteusState::kHasPosition | MoteusState::kHasVelocity |
              MoteusState::kHasTorque | MoteusState::kHasFault;
      s.mode = moteus_mode_;
      s.fault = moteus_fault_;
      s.position_rev = q_joint_rad_ * g / kTwoPi;
      s.velocity_rev_s = dq_joint_rad_s_ * g / kTwoPi;
      s.torque_Nm = tau_Nm;
      for (; replies_owed_ > 0 && n < out.size(); --replies_owed_)
        out[n++] = encode_moteus_reply(config_.id, moteus_reply_to_, s);
      break;
    }
    case QddProtocol::kOdrive: {
      if (n < out.size())
        out[n++] = encode_odrive_encoder_estimates(config_.id,
                                                   {q_joint_rad_ * g / kTwoPi, dq_joint_rad_s_ * g / kTwoPi});
      if (n < out.size()) out[n++] = encode_odrive_torques(config_.id, {odrive_input_Nm_, tau_Nm});
      if (config_.heartbeat_ms > 0 && now_ns >= next_heartbeat_ns_ && n < out.size()) {
        next_heartbeat_ns_ = now_ns + std::int64_t{config_.heartbeat_ms} * 1'000'000;
        OdriveHeartbeat h;
        h.axis_error = odrive_error_;
        h.axis_state = odrive_state_;
        out[n++] = encode_odrive_heartbeat(config_.id, h);
      }
      break;
    }
  }
  return n;
}

}  // namespace tandem::drivers
