// The MIT-mode codec (drivers/motor/mit_codec.hpp) on any frame, with any
// ranges the vehicle file could give. Checked for every frame: the reply
// decoder takes exactly the classical, standard-id, non-error frames of
// length 6..8; what it decodes is finite, within the ranges, independent of
// the bytes past the payload, and survives re-encoding unchanged (the same
// bytes, so quantization is idempotent); the same for the command decoder on
// 8-byte frames; no frame is both a special frame and a command. The range
// fields, as read before they are made sane, are also encoded as a command
// (NaN, infinities, anything): it must decode, within the ranges, and never
// pack into a special frame.
// Input: [p_max f64] [v_max f64] [kp_max f64] [kd_max f64] [t_max f64]
//        then frame records (tests/fuzz/can_input.hpp).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "drivers/motor/mit_codec.hpp"
#include "tests/fuzz/can_input.hpp"

namespace {

using namespace tandem::drivers;
using namespace tandem::fuzz;

// Host (CAN_MASTER) and the first drive ids: replies and commands.
constexpr std::array<std::uint32_t, 4> kIds{0x000, 0x001, 0x002, 0x003};

// What the vehicle file accepts for each MIT range (vehicle/vehicle_can.cpp).
constexpr double kRangeMin = 1e-3;
constexpr double kRangeMax = 1e4;

bool within(double x, double lo, double hi) {
  return std::isfinite(x) && x >= lo && x <= hi;
}

bool same(const MitReply& a, const MitReply& b) {
  return a.drive_id == b.drive_id && a.p_rad == b.p_rad && a.v_rad_s == b.v_rad_s && a.t_Nm == b.t_Nm &&
         a.len == b.len && a.extra6 == b.extra6 && a.error == b.error;
}

bool same(const MitCommand& a, const MitCommand& b) {
  return a.p_rad == b.p_rad && a.v_rad_s == b.v_rad_s && a.kp_Nm_rad == b.kp_Nm_rad &&
         a.kd_Nms_rad == b.kd_Nms_rad && a.t_Nm == b.t_Nm;
}

bool same_payload(const CanFrame& a, const CanFrame& b) {
  if (a.len != b.len) return false;
  for (std::size_t i = 0; i < a.len; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

void check_command(const MitCommand& c, const MitRanges& r) {
  FUZZ_CHECK(within(c.p_rad, -r.p_max_rad, r.p_max_rad));
  FUZZ_CHECK(within(c.v_rad_s, -r.v_max_rad_s, r.v_max_rad_s));
  FUZZ_CHECK(within(c.kp_Nm_rad, 0.0, r.kp_max_Nm_rad));
  FUZZ_CHECK(within(c.kd_Nms_rad, 0.0, r.kd_max_Nms_rad));
  FUZZ_CHECK(within(c.t_Nm, -r.t_max_Nm, r.t_max_Nm));
}

void check_reply_frame(const CanFrame& f, const MitRanges& r) {
  MitReply a;
  const bool ok = decode_mit_reply(f, r, a);
  FUZZ_CHECK(ok == (!f.fd && !f.extended && !f.error && f.len >= 6 && f.len <= 8));
  MitReply b;
  FUZZ_CHECK(decode_mit_reply(repoisoned(f, 0xA5), r, b) == ok);
  if (!ok) return;
  FUZZ_CHECK(same(a, b));
  FUZZ_CHECK(a.len == f.len && a.drive_id == f.data[0]);
  FUZZ_CHECK(within(a.p_rad, -r.p_max_rad, r.p_max_rad));
  FUZZ_CHECK(within(a.v_rad_s, -r.v_max_rad_s, r.v_max_rad_s));
  FUZZ_CHECK(within(a.t_Nm, -r.t_max_Nm, r.t_max_Nm));
  const CanFrame again = encode_mit_reply(static_cast<std::uint8_t>(f.id & 0xFFU), r, a);
  FUZZ_CHECK(same_payload(again, f));
  MitReply c;
  FUZZ_CHECK(decode_mit_reply(again, r, c) && same(a, c));
}

void check_command_frame(const CanFrame& f, const MitRanges& r) {
  const MitSpecial special = mit_special(f);
  MitCommand a;
  const bool ok = decode_mit_command(f, r, a);
  FUZZ_CHECK(!(ok && special != MitSpecial::kNone));
  const bool classical8 = !f.fd && !f.extended && !f.error && f.len == 8;
  FUZZ_CHECK(ok == (classical8 && special == MitSpecial::kNone));
  FUZZ_CHECK(mit_special(repoisoned(f, 0xFF)) == special);
  if (special != MitSpecial::kNone)
    FUZZ_CHECK(same_payload(encode_mit_special(static_cast<std::uint8_t>(f.id & 0xFFU), special), f));
  MitCommand b;
  FUZZ_CHECK(decode_mit_command(repoisoned(f, 0x5A), r, b) == ok);
  if (!ok) return;
  FUZZ_CHECK(same(a, b));
  check_command(a, r);
  const CanFrame again = encode_mit_command(static_cast<std::uint8_t>(f.id & 0xFFU), r, a);
  FUZZ_CHECK(same_payload(again, f));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const MitCommand raw{in.f64(), in.f64(), in.f64(), in.f64(), in.f64()};
  MitRanges r;
  r.p_max_rad = in_range(raw.p_rad, kRangeMin, kRangeMax, 12.5);
  r.v_max_rad_s = in_range(raw.v_rad_s, kRangeMin, kRangeMax, 50.0);
  r.kp_max_Nm_rad = in_range(raw.kp_Nm_rad, kRangeMin, kRangeMax, 500.0);
  r.kd_max_Nms_rad = in_range(raw.kd_Nms_rad, kRangeMin, kRangeMax, 5.0);
  r.t_max_Nm = in_range(raw.t_Nm, kRangeMin, kRangeMax, 18.0);

  const CanFrame cmd = encode_mit_command(1, r, raw);
  FUZZ_CHECK(!cmd.fd && !cmd.extended && cmd.len == 8 && cmd.id == 1U);
  FUZZ_CHECK(mit_special(cmd) == MitSpecial::kNone);
  MitCommand decoded;
  FUZZ_CHECK(decode_mit_command(cmd, r, decoded));
  check_command(decoded, r);
  if (std::isnan(raw.kp_Nm_rad)) FUZZ_CHECK(decoded.kp_Nm_rad == 0.0);
  if (std::isnan(raw.kd_Nms_rad)) FUZZ_CHECK(decoded.kd_Nms_rad == 0.0);

  while (!in.empty()) {
    const CanFrame f = read_frame(in, kIds, 0x00);
    check_reply_frame(f, r);
    check_command_frame(f, r);
  }
  return 0;
}
