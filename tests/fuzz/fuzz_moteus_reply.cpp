// The moteus codec (drivers/motor/moteus_codec.hpp) on frames of any id,
// content and length: the host's reply decoder, and the drive end's request
// decoder on the same frames.
// Checked: neither reads past the payload length (the same result with other
// bytes beyond it); a reply is accepted only from a non-error frame to the
// host (id & 0x7F == source, bits 15 and 7 clear), its servo is id bits
// 14..8, its values are finite and mode and fault in 0..127 where the has
// bits say; the accepted state re-encoded by encode_moteus_reply decodes to
// the same registers (floats: the values rounded to float), and that is a
// fixed point; a command built from it decodes at the drive end to what was
// commanded; an accepted request has its ids from the frame id and values
// that are finite or NaN.
// Input: [source u8, masked 0x7F] then frame records (tests/fuzz/can_input.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "drivers/can/frame.hpp"
#include "drivers/motor/moteus_codec.hpp"
#include "tests/fuzz/can_input.hpp"

namespace {

using namespace tandem::drivers;
using namespace tandem::fuzz;

constexpr std::uint8_t kAll = MoteusState::kHasMode | MoteusState::kHasPosition | MoteusState::kHasVelocity |
                              MoteusState::kHasTorque | MoteusState::kHasFault;

bool same(const MoteusState& a, const MoteusState& b) {
  return a.has == b.has && a.mode == b.mode && a.fault == b.fault && a.position_rev == b.position_rev &&
         a.velocity_rev_s == b.velocity_rev_s && a.torque_Nm == b.torque_Nm;
}

bool same(const MoteusRequest& a, const MoteusRequest& b) {
  // NaN is a documented value here: compare it as one.
  const auto eq = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.source == b.source && a.dest == b.dest && a.reply == b.reply && a.writes_mode == b.writes_mode &&
         a.mode == b.mode && a.writes_ff_torque == b.writes_ff_torque && eq(a.ff_torque_Nm, b.ff_torque_Nm) &&
         eq(a.kp_scale, b.kp_scale) && eq(a.kd_scale, b.kd_scale) && a.writes_watchdog == b.writes_watchdog &&
         eq(a.watchdog_s, b.watchdog_s) && a.reads == b.reads;
}

/// What the command's int16 writes carry (0.01 N m, 1 ms; rounded, saturated
/// at +-32767 counts, NaN as the NaN code), scaled back as the drive end reads it.
double as_int16(double v, double lsb) {
  if (std::isnan(v)) return std::numeric_limits<double>::quiet_NaN();
  return std::clamp(std::round(v / lsb), -32767.0, 32767.0) * lsb;
}

double as_float(double v) {
  return static_cast<double>(static_cast<float>(v));
}

bool valid_fd_len(std::uint8_t len) {
  return dlc_to_len(fd_len_to_dlc(len), true) == len;
}

void check_state(const MoteusState& s) {
  FUZZ_CHECK((s.has & ~kAll) == 0);
  FUZZ_CHECK((s.has & MoteusState::kHasMode) == 0 || s.mode <= 127);
  FUZZ_CHECK((s.has & MoteusState::kHasFault) == 0 || s.fault <= 127);
  FUZZ_CHECK((s.has & MoteusState::kHasPosition) == 0 || std::isfinite(s.position_rev));
  FUZZ_CHECK((s.has & MoteusState::kHasVelocity) == 0 || std::isfinite(s.velocity_rev_s));
  FUZZ_CHECK((s.has & MoteusState::kHasTorque) == 0 || std::isfinite(s.torque_Nm));
}

// An accepted reply, re-encoded the way a drive end would send it.
void check_reencode(std::uint8_t servo, std::uint8_t source, const MoteusState& s) {
  const CanFrame e1 = encode_moteus_reply(servo, source, s);
  FUZZ_CHECK(e1.fd && e1.extended == (e1.id > 0x7FFU) && valid_fd_len(e1.len));
  std::uint8_t servo1 = 0;
  MoteusState d1;
  if (!decode_moteus_reply(e1, source, servo1, d1)) {
    FUZZ_CHECK(s.has == 0);  // nothing to encode: an empty frame, no reply subframe
    return;
  }
  FUZZ_CHECK(servo1 == servo && d1.has == s.has);
  const auto has = [&s](std::uint8_t bit) { return (s.has & bit) != 0; };
  FUZZ_CHECK(!has(MoteusState::kHasMode) || d1.mode == s.mode);
  FUZZ_CHECK(!has(MoteusState::kHasFault) || d1.fault == s.fault);
  FUZZ_CHECK(!has(MoteusState::kHasPosition) || d1.position_rev == as_float(s.position_rev));
  FUZZ_CHECK(!has(MoteusState::kHasVelocity) || d1.velocity_rev_s == as_float(s.velocity_rev_s));
  FUZZ_CHECK(!has(MoteusState::kHasTorque) || d1.torque_Nm == as_float(s.torque_Nm));
  std::uint8_t servo2 = 0;
  MoteusState d2;
  FUZZ_CHECK(decode_moteus_reply(encode_moteus_reply(servo, source, d1), source, servo2, d2));
  FUZZ_CHECK(servo2 == servo && same(d1, d2));
}

// A command with values from the reply (any finite double), as the drive end sees it.
void check_command(std::uint8_t source, std::uint8_t servo, const MoteusState& s) {
  MoteusCommand c;
  c.run = (s.has & MoteusState::kHasTorque) != 0;
  c.ff_torque_Nm = s.torque_Nm;
  c.watchdog_s = s.velocity_rev_s;
  c.query = (s.has & MoteusState::kHasFault) != 0;
  const CanFrame f = encode_moteus_command(source, servo, c);
  FUZZ_CHECK(f.extended && f.fd && f.brs && valid_fd_len(f.len));
  FUZZ_CHECK(f.id == moteus_request_id(source, servo, c.query));
  MoteusRequest q;
  FUZZ_CHECK(decode_moteus_request(f, q));
  FUZZ_CHECK(q.source == source && q.dest == (servo & 0x7FU) && q.reply == c.query);
  FUZZ_CHECK(q.writes_mode && q.mode == (c.run ? moteus_mode::kPosition : moteus_mode::kStopped));
  FUZZ_CHECK(q.writes_ff_torque == c.run && q.writes_watchdog == c.run);
  if (c.run) {
    FUZZ_CHECK(q.ff_torque_Nm == as_int16(c.ff_torque_Nm, 0.01) &&
               q.watchdog_s == as_int16(c.watchdog_s, 0.001));
    FUZZ_CHECK(q.kp_scale == 0.0 && q.kd_scale == 0.0);
  } else {
    FUZZ_CHECK(q.kp_scale == 1.0 && q.kd_scale == 1.0);
  }
  FUZZ_CHECK(q.reads == (c.query ? kAll : 0));
}

void check_request(const CanFrame& f, const MoteusRequest& q) {
  FUZZ_CHECK(!f.error && (f.id & 0x80U) == 0);
  FUZZ_CHECK(q.source == ((f.id >> 8) & 0x7FU) && q.dest == (f.id & 0x7FU) &&
             q.reply == ((f.id & 0x8000U) != 0));
  FUZZ_CHECK(!q.writes_mode || q.mode <= 127);
  FUZZ_CHECK((q.reads & ~kAll) == 0);
  for (const double v : {q.ff_torque_Nm, q.kp_scale, q.kd_scale, q.watchdog_s}) FUZZ_CHECK(!std::isinf(v));
  // Unwritten registers keep their per-frame defaults.
  FUZZ_CHECK(q.writes_ff_torque || q.ff_torque_Nm == 0.0);
  FUZZ_CHECK(q.writes_watchdog || q.watchdog_s == 0.0);
  FUZZ_CHECK(q.writes_mode || q.mode == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const auto source = static_cast<std::uint8_t>(in.u8() & 0x7FU);
  const std::array<std::uint32_t, 8> ids{
      moteus_reply_id(1, source),         moteus_reply_id(2, source),         moteus_reply_id(3, source),
      moteus_reply_id(4, source),         moteus_reply_id(5, source),         moteus_reply_id(6, source),
      moteus_request_id(source, 1, true), moteus_request_id(source, 1, false)};
  while (!in.empty()) {
    const CanFrame f = read_frame(in, ids, 0x00);
    const CanFrame twin = repoisoned(f, 0xFF);

    std::uint8_t servo = 0xEE, twin_servo = 0xEE;
    MoteusState s, twin_s;
    const bool ok = decode_moteus_reply(f, source, servo, s);
    FUZZ_CHECK(decode_moteus_reply(twin, source, twin_servo, twin_s) == ok);
    FUZZ_CHECK(servo == twin_servo && same(s, twin_s));
    if (ok) {
      FUZZ_CHECK(!f.error && (f.id & 0x7FU) == source && (f.id & 0x8080U) == 0);
      FUZZ_CHECK(servo == ((f.id >> 8) & 0x7FU));
      check_state(s);
      check_reencode(servo, source, s);
      check_command(source, servo, s);
    } else {
      FUZZ_CHECK(servo == 0xEE && same(s, MoteusState{}));  // left alone
    }

    MoteusRequest q, twin_q;
    const bool req = decode_moteus_request(f, q);
    FUZZ_CHECK(decode_moteus_request(twin, twin_q) == req);
    FUZZ_CHECK(same(q, twin_q));
    if (req) check_request(f, q);
  }
  return 0;
}
