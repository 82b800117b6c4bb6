// The ODrive CANSimple 0.6 decoders (drivers/motor/odrive_codec.hpp): the
// host's (heartbeat, encoder estimates, torques) and the drive end's
// (Set_Axis_State, Set_Controller_Mode, Set_Input_Torque), on frames of any
// id, kind, length and content.
// Checked: odrive_split_id takes exactly the 11-bit non-error frames and
// splits the id as node << 5 | cmd; each decoder accepts exactly the
// classical frames of its own command with the bytes it needs, and (floats)
// only finite values, checked against the raw bytes here; the same frame
// with other bytes past its length decodes the same (nothing beyond it is
// read); re-encoding what was decoded gives the same payload bytes (floats
// bit for bit) and decodes to the same values.
// Input: [node u8, masked to 6 bits] then frame records (tests/fuzz/can_input.hpp).
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "drivers/motor/odrive_codec.hpp"
#include "tests/fuzz/can_input.hpp"

namespace {

using namespace tandem::drivers;
using namespace tandem::fuzz;

std::uint32_t raw_u32(const CanFrame& f, std::size_t at) {
  return std::uint32_t{f.data[at]} | std::uint32_t{f.data[at + 1]} << 8 |
         std::uint32_t{f.data[at + 2]} << 16 | std::uint32_t{f.data[at + 3]} << 24;
}

bool raw_finite(const CanFrame& f, std::size_t at) {
  return std::isfinite(std::bit_cast<float>(raw_u32(f, at)));
}

bool same_payload(const CanFrame& a, const CanFrame& b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

// An encoder's frame: the id it was asked for, classical, DLC 8.
void check_encoded(const CanFrame& e, std::uint32_t id) {
  FUZZ_CHECK(e.id == id && !e.extended && !e.fd && !e.brs && !e.error && e.len == 8);
}

void check_heartbeat(const CanFrame& f, const CanFrame& twin, bool mine, std::uint8_t node) {
  OdriveHeartbeat h;
  OdriveHeartbeat ht;
  const bool ok = decode_odrive_heartbeat(f, h);
  FUZZ_CHECK(ok == (mine && f.len >= 8));
  FUZZ_CHECK(decode_odrive_heartbeat(twin, ht) == ok);
  if (!ok) return;
  FUZZ_CHECK(h.axis_error == ht.axis_error && h.axis_state == ht.axis_state &&
             h.procedure_result == ht.procedure_result && h.trajectory_done == ht.trajectory_done);
  FUZZ_CHECK(h.axis_error == raw_u32(f, 0) && h.axis_state == f.data[4] && h.procedure_result == f.data[5] &&
             h.trajectory_done == ((f.data[6] & 1U) != 0));
  const CanFrame e = encode_odrive_heartbeat(node, h);
  check_encoded(e, f.id);
  // Byte 6 keeps only the flag, byte 7 is reserved: both written as 0 otherwise.
  FUZZ_CHECK(same_payload(e, f, 6) && e.data[6] == (f.data[6] & 1U) && e.data[7] == 0);
  OdriveHeartbeat back;
  FUZZ_CHECK(decode_odrive_heartbeat(e, back));
  FUZZ_CHECK(back.axis_error == h.axis_error && back.axis_state == h.axis_state &&
             back.procedure_result == h.procedure_result && back.trajectory_done == h.trajectory_done);
}

void check_estimates(const CanFrame& f, const CanFrame& twin, bool mine, std::uint8_t node) {
  OdriveEncoderEstimates v;
  OdriveEncoderEstimates vt;
  const bool ok = decode_odrive_encoder_estimates(f, v);
  FUZZ_CHECK(ok == (mine && f.len >= 8 && raw_finite(f, 0) && raw_finite(f, 4)));
  FUZZ_CHECK(decode_odrive_encoder_estimates(twin, vt) == ok);
  if (!ok) return;
  FUZZ_CHECK(std::isfinite(v.pos_rev) && std::isfinite(v.vel_rev_s));
  FUZZ_CHECK(std::bit_cast<std::uint64_t>(v.pos_rev) == std::bit_cast<std::uint64_t>(vt.pos_rev) &&
             std::bit_cast<std::uint64_t>(v.vel_rev_s) == std::bit_cast<std::uint64_t>(vt.vel_rev_s));
  const CanFrame e = encode_odrive_encoder_estimates(node, v);
  check_encoded(e, f.id);
  FUZZ_CHECK(same_payload(e, f, 8));
  OdriveEncoderEstimates back;
  FUZZ_CHECK(decode_odrive_encoder_estimates(e, back));
  FUZZ_CHECK(back.pos_rev == v.pos_rev && back.vel_rev_s == v.vel_rev_s);
}

void check_torques(const CanFrame& f, const CanFrame& twin, bool mine, std::uint8_t node) {
  OdriveTorques v;
  OdriveTorques vt;
  const bool ok = decode_odrive_torques(f, v);
  FUZZ_CHECK(ok == (mine && f.len >= 8 && raw_finite(f, 0) && raw_finite(f, 4)));
  FUZZ_CHECK(decode_odrive_torques(twin, vt) == ok);
  if (!ok) return;
  FUZZ_CHECK(std::isfinite(v.target_Nm) && std::isfinite(v.estimate_Nm));
  FUZZ_CHECK(std::bit_cast<std::uint64_t>(v.target_Nm) == std::bit_cast<std::uint64_t>(vt.target_Nm) &&
             std::bit_cast<std::uint64_t>(v.estimate_Nm) == std::bit_cast<std::uint64_t>(vt.estimate_Nm));
  const CanFrame e = encode_odrive_torques(node, v);
  check_encoded(e, f.id);
  FUZZ_CHECK(same_payload(e, f, 8));
  OdriveTorques back;
  FUZZ_CHECK(decode_odrive_torques(e, back));
  FUZZ_CHECK(back.target_Nm == v.target_Nm && back.estimate_Nm == v.estimate_Nm);
}

void check_axis_state(const CanFrame& f, const CanFrame& twin, bool mine, std::uint8_t node) {
  std::uint32_t s = 0;
  std::uint32_t st = 0;
  const bool ok = decode_odrive_set_axis_state(f, s);
  FUZZ_CHECK(ok == (mine && f.len >= 4));
  FUZZ_CHECK(decode_odrive_set_axis_state(twin, st) == ok);
  if (!ok) return;
  FUZZ_CHECK(s == st && s == raw_u32(f, 0));
  const CanFrame e = encode_odrive_set_axis_state(node, s);
  check_encoded(e, f.id);
  FUZZ_CHECK(same_payload(e, f, 4));
  std::uint32_t back = 0;
  FUZZ_CHECK(decode_odrive_set_axis_state(e, back) && back == s);
}

void check_controller_mode(const CanFrame& f, const CanFrame& twin, bool mine, std::uint8_t node) {
  std::uint32_t control = 0;
  std::uint32_t input = 0;
  std::uint32_t control_t = 0;
  std::uint32_t input_t = 0;
  const bool ok = decode_odrive_set_controller_mode(f, control, input);
  FUZZ_CHECK(ok == (mine && f.len >= 8));
  FUZZ_CHECK(decode_odrive_set_controller_mode(twin, control_t, input_t) == ok);
  if (!ok) return;
  FUZZ_CHECK(control == control_t && input == input_t && control == raw_u32(f, 0) && input == raw_u32(f, 4));
  const CanFrame e = encode_odrive_set_controller_mode(node, control, input);
  check_encoded(e, f.id);
  FUZZ_CHECK(same_payload(e, f, 8));
  std::uint32_t control_back = 0;
  std::uint32_t input_back = 0;
  FUZZ_CHECK(decode_odrive_set_controller_mode(e, control_back, input_back));
  FUZZ_CHECK(control_back == control && input_back == input);
}

void check_input_torque(const CanFrame& f, const CanFrame& twin, bool mine, std::uint8_t node) {
  double t = 0.0;
  double tt = 0.0;
  const bool ok = decode_odrive_set_input_torque(f, t);
  FUZZ_CHECK(ok == (mine && f.len >= 4 && raw_finite(f, 0)));
  FUZZ_CHECK(decode_odrive_set_input_torque(twin, tt) == ok);
  if (!ok) return;
  FUZZ_CHECK(std::isfinite(t) && std::bit_cast<std::uint64_t>(t) == std::bit_cast<std::uint64_t>(tt));
  const CanFrame e = encode_odrive_set_input_torque(node, t);
  check_encoded(e, f.id);
  FUZZ_CHECK(same_payload(e, f, 4));
  double back = 0.0;
  FUZZ_CHECK(decode_odrive_set_input_torque(e, back) && back == t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const auto node = static_cast<std::uint8_t>(in.u8() & 0x3FU);
  const auto neighbour = static_cast<std::uint8_t>(node ^ 1U);
  // What tandem and the drive end listen to, plus what else an ODrive sends
  // and the same message of the neighbouring node.
  const std::array<std::uint32_t, 12> ids{
      odrive_id(node, odrive_cmd::kHeartbeat),      odrive_id(node, odrive_cmd::kEncoderEstimates),
      odrive_id(node, odrive_cmd::kTorques),        odrive_id(node, odrive_cmd::kGetError),
      odrive_id(node, odrive_cmd::kSetAxisState),   odrive_id(node, odrive_cmd::kSetControllerMode),
      odrive_id(node, odrive_cmd::kSetInputTorque), odrive_id(node, odrive_cmd::kClearErrors),
      odrive_id(node, odrive_cmd::kEstop),          odrive_id(node, 0x00),
      odrive_id(neighbour, odrive_cmd::kHeartbeat), odrive_id(neighbour, odrive_cmd::kEncoderEstimates)};
  while (!in.empty()) {
    const CanFrame f = read_frame(in, ids, 0x00);
    const CanFrame twin = repoisoned(f, 0xFF);

    std::uint8_t n = 0xFF;
    std::uint8_t cmd = 0xFF;
    const bool split = odrive_split_id(f, n, cmd);
    FUZZ_CHECK(split == (!f.error && !f.extended && f.id <= 0x7FFU));
    std::uint8_t nt = 0;
    std::uint8_t ct = 0;
    FUZZ_CHECK(odrive_split_id(twin, nt, ct) == split);
    if (split) {
      FUZZ_CHECK(n == f.id >> 5 && cmd == (f.id & 0x1FU) && odrive_id(n, cmd) == f.id);
      FUZZ_CHECK(n == nt && cmd == ct);
    }
    // ODrive is classical CAN only: an FD frame is never one of its messages.
    const bool classical = split && !f.fd;
    check_heartbeat(f, twin, classical && cmd == odrive_cmd::kHeartbeat, n);
    check_estimates(f, twin, classical && cmd == odrive_cmd::kEncoderEstimates, n);
    check_torques(f, twin, classical && cmd == odrive_cmd::kTorques, n);
    check_axis_state(f, twin, classical && cmd == odrive_cmd::kSetAxisState, n);
    check_controller_mode(f, twin, classical && cmd == odrive_cmd::kSetControllerMode, n);
    check_input_torque(f, twin, classical && cmd == odrive_cmd::kSetInputTorque, n);
  }
  return 0;
}
