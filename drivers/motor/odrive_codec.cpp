#include "drivers/motor/odrive_codec.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>

namespace tandem::drivers {
namespace {

// ODrive's generated 0.6 code sends every message tandem reads or writes
// (Clear_Errors aside) with DLC 8; the drive-to-host decoders ask for all 8.
constexpr std::uint8_t kFullLen = 8;

CanFrame frame_for(std::uint8_t node, std::uint8_t cmd, std::uint8_t len) noexcept {
  CanFrame f;
  f.id = odrive_id(node, cmd);
  f.len = len;
  return f;
}

void put_u32(CanFrame& f, std::size_t at, std::uint32_t v) noexcept {
  for (std::size_t i = 0; i < 4; ++i) f.data[at + i] = static_cast<std::uint8_t>((v >> (8U * i)) & 0xFFU);
}

std::uint32_t get_u32(const CanFrame& f, std::size_t at) noexcept {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= std::uint32_t{f.data[at + i]} << (8U * i);
  return v;
}

// The wire must never carry NaN or inf (the drive would act on it), and a
// finite double beyond float range must not round to inf on the cast.
void put_f32(CanFrame& f, std::size_t at, double v) noexcept {
  constexpr auto kMax = static_cast<double>(std::numeric_limits<float>::max());
  const float x = std::isfinite(v) ? static_cast<float>(std::clamp(v, -kMax, kMax)) : 0.0F;
  put_u32(f, at, std::bit_cast<std::uint32_t>(x));
}

bool get_f32(const CanFrame& f, std::size_t at, double& out) noexcept {
  const float x = std::bit_cast<float>(get_u32(f, at));
  if (!std::isfinite(x)) return false;
  out = static_cast<double>(x);
  return true;
}

// CANSimple runs on classical CAN only: an FD frame with an ODrive-looking
// id is someone else's traffic.
bool is_cmd(const CanFrame& f, std::uint8_t cmd, std::uint8_t min_len) noexcept {
  std::uint8_t node = 0;
  std::uint8_t got = 0;
  return odrive_split_id(f, node, got) && !f.fd && got == cmd && f.len >= min_len;
}

}  // namespace

CanFrame encode_odrive_set_axis_state(std::uint8_t node, std::uint32_t state) noexcept {
  CanFrame f = frame_for(node, odrive_cmd::kSetAxisState, kFullLen);
  put_u32(f, 0, state);
  return f;
}

CanFrame encode_odrive_set_controller_mode(std::uint8_t node, std::uint32_t control_mode,
                                           std::uint32_t input_mode) noexcept {
  CanFrame f = frame_for(node, odrive_cmd::kSetControllerMode, kFullLen);
  put_u32(f, 0, control_mode);
  put_u32(f, 4, input_mode);
  return f;
}

CanFrame encode_odrive_set_input_torque(std::uint8_t node, double torque_Nm) noexcept {
  CanFrame f = frame_for(node, odrive_cmd::kSetInputTorque, kFullLen);
  put_f32(f, 0, torque_Nm);
  return f;
}

CanFrame encode_odrive_clear_errors(std::uint8_t node) noexcept {
  // 0.6 reads one byte, "identify", which tandem never asks for; 0.5 reads
  // no payload.
  return frame_for(node, odrive_cmd::kClearErrors, 1);
}

bool odrive_split_id(const CanFrame& f, std::uint8_t& node, std::uint8_t& cmd) noexcept {
  if (f.error || f.extended || f.id > 0x7FFU) return false;
  node = static_cast<std::uint8_t>(f.id >> 5);
  cmd = static_cast<std::uint8_t>(f.id & 0x1FU);
  return true;
}

bool decode_odrive_heartbeat(const CanFrame& f, OdriveHeartbeat& out) noexcept {
  // Bytes 0..6 carry all there is, but every 0.6 firmware sends 8: a shorter
  // heartbeat is not one, and taking it would let a truncated frame report
  // "no error".
  if (!is_cmd(f, odrive_cmd::kHeartbeat, kFullLen)) return false;
  out.axis_error = get_u32(f, 0);
  out.axis_state = f.data[4];
  out.procedure_result = f.data[5];
  out.trajectory_done = (f.data[6] & 0x01U) != 0;
  return true;
}

bool decode_odrive_encoder_estimates(const CanFrame& f, OdriveEncoderEstimates& out) noexcept {
  OdriveEncoderEstimates e;
  if (!is_cmd(f, odrive_cmd::kEncoderEstimates, kFullLen) || !get_f32(f, 0, e.pos_rev) ||
      !get_f32(f, 4, e.vel_rev_s))
    return false;
  out = e;
  return true;
}

bool decode_odrive_torques(const CanFrame& f, OdriveTorques& out) noexcept {
  OdriveTorques t;
  if (!is_cmd(f, odrive_cmd::kTorques, kFullLen) || !get_f32(f, 0, t.target_Nm) ||
      !get_f32(f, 4, t.estimate_Nm))
    return false;
  out = t;
  return true;
}

CanFrame encode_odrive_heartbeat(std::uint8_t node, const OdriveHeartbeat& h) noexcept {
  CanFrame f = frame_for(node, odrive_cmd::kHeartbeat, kFullLen);
  put_u32(f, 0, h.axis_error);
  f.data[4] = h.axis_state;
  f.data[5] = h.procedure_result;
  f.data[6] = h.trajectory_done ? 0x01U : 0x00U;
  return f;
}

CanFrame encode_odrive_encoder_estimates(std::uint8_t node, const OdriveEncoderEstimates& e) noexcept {
  CanFrame f = frame_for(node, odrive_cmd::kEncoderEstimates, kFullLen);
  put_f32(f, 0, e.pos_rev);
  put_f32(f, 4, e.vel_rev_s);
  return f;
}

bool decode_odrive_error(const CanFrame& f, OdriveError& out) noexcept {
  if (!is_cmd(f, odrive_cmd::kGetError, kFullLen)) return false;
  out.active_errors = get_u32(f, 0);
  out.disarm_reason = get_u32(f, 4);
  return true;
}

CanFrame encode_odrive_error(std::uint8_t node, const OdriveError& e) noexcept {
  CanFrame f = frame_for(node, odrive_cmd::kGetError, kFullLen);
  put_u32(f, 0, e.active_errors);
  put_u32(f, 4, e.disarm_reason);
  return f;
}

CanFrame encode_odrive_torques(std::uint8_t node, const OdriveTorques& t) noexcept {
  CanFrame f = frame_for(node, odrive_cmd::kTorques, kFullLen);
  put_f32(f, 0, t.target_Nm);
  put_f32(f, 4, t.estimate_Nm);
  return f;
}

// The drive end reads only the bytes it needs: the 0.5 firmware does not
// check the DLC, and hosts send Set_Axis_State and Set_Input_Torque with 4.
bool decode_odrive_set_axis_state(const CanFrame& f, std::uint32_t& state) noexcept {
  if (!is_cmd(f, odrive_cmd::kSetAxisState, 4)) return false;
  state = get_u32(f, 0);
  return true;
}

bool decode_odrive_set_controller_mode(const CanFrame& f, std::uint32_t& control_mode,
                                       std::uint32_t& input_mode) noexcept {
  if (!is_cmd(f, odrive_cmd::kSetControllerMode, 8)) return false;
  control_mode = get_u32(f, 0);
  input_mode = get_u32(f, 4);
  return true;
}

bool decode_odrive_set_input_torque(const CanFrame& f, double& torque_Nm) noexcept {
  double t = 0.0;
  if (!is_cmd(f, odrive_cmd::kSetInputTorque, 4) || !get_f32(f, 0, t)) return false;
  torque_Nm = t;
  return true;
}

}  // namespace tandem::drivers
