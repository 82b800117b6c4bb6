#include "drivers/motor/mit_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace tandem::drivers {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<int> bytes(const CanFrame& f) {
  return {f.data.begin(), f.data.begin() + f.len};
}

CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> data) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  return f;
}

// One code of a field: the error bound of a round trip.
double quantum(double lo, double hi, int bits) {
  return (hi - lo) / static_cast<double>((1U << bits) - 1U);
}

// The AK80-9 ranges of the worked examples (docs: issue 19, section 1.8).
MitRanges ak80_9() {
  MitRanges r;
  r.p_max_rad = 12.5;
  r.v_max_rad_s = 50.0;
  r.kp_max_Nm_rad = 500.0;
  r.kd_max_Nms_rad = 5.0;
  r.t_max_Nm = 18.0;
  return r;
}

MitCommand decoded_command(const CanFrame& f, const MitRanges& r) {
  MitCommand c;
  EXPECT_TRUE(decode_mit_command(f, r, c));
  return c;
}

void expect_same(const MitCommand& a, const MitCommand& b) {
  EXPECT_EQ(a.p_rad, b.p_rad);
  EXPECT_EQ(a.v_rad_s, b.v_rad_s);
  EXPECT_EQ(a.kp_Nm_rad, b.kp_Nm_rad);
  EXPECT_EQ(a.kd_Nms_rad, b.kd_Nms_rad);
  EXPECT_EQ(a.t_Nm, b.t_Nm);
}

TEST(MitCodec, WorkedCommandExample) {
  const MitRanges r = ak80_9();
  const CanFrame f = encode_mit_command(1, r, {1.0, 0.0, 20.0, 0.5, 1.5});
  EXPECT_EQ(f.id, 0x001U);
  EXPECT_FALSE(f.fd);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x8A, 0x3C, 0x7F, 0xF0, 0xA3, 0x19, 0x98, 0xAA}));
  const MitCommand c = decoded_command(f, r);
  EXPECT_NEAR(c.p_rad, 0.99966, 5e-6);
  EXPECT_NEAR(c.v_rad_s, -0.0122, 5e-5);
  EXPECT_NEAR(c.kp_Nm_rad, 19.902, 5e-4);
  EXPECT_NEAR(c.kd_Nms_rad, 0.4994, 5e-5);
  EXPECT_NEAR(c.t_Nm, 1.4989, 5e-5);
}

TEST(MitCodec, WorkedReplyExample) {
  const MitRanges r = ak80_9();
  MitReply in;
  in.drive_id = 1;
  in.p_rad = -0.5;
  in.v_rad_s = 2.0;
  in.t_Nm = -3.0;
  const CanFrame f = encode_mit_reply(0x000, r, in);
  EXPECT_EQ(f.id, 0x000U);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x01, 0x7A, 0xE0, 0x85, 0x16, 0xAA}));
  MitReply out;
  ASSERT_TRUE(decode_mit_reply(f, r, out));
  EXPECT_EQ(out.drive_id, 1);
  EXPECT_EQ(out.len, 6);
  EXPECT_NEAR(out.p_rad, -0.50031, 5e-6);
  EXPECT_NEAR(out.v_rad_s, 1.99023, 5e-6);
  EXPECT_NEAR(out.t_Nm, -3.00220, 5e-6);

  // The CubeMars 8-byte form: 30 deg C, no error.
  in.len = 8;
  in.extra6 = 30;
  EXPECT_EQ(bytes(encode_mit_reply(0x000, r, in)),
            (std::vector<int>{0x01, 0x7A, 0xE0, 0x85, 0x16, 0xAA, 0x1E, 0x00}));
}

TEST(MitCodec, SpecialFrames) {
  const MitRanges r = ak80_9();
  const struct {
    MitSpecial s;
    int last;
  } cases[] = {
      {MitSpecial::kEnterMotorMode, 0xFC}, {MitSpecial::kExitMotorMode, 0xFD}, {MitSpecial::kSetZero, 0xFE}};
  for (const auto& c : cases) {
    const CanFrame f = encode_mit_special(3, c.s);
    EXPECT_EQ(f.id, 3U);
    EXPECT_FALSE(f.fd);
    EXPECT_EQ(bytes(f), (std::vector<int>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, c.last}));
    EXPECT_EQ(mit_special(f), c.s);
    MitCommand cmd;
    EXPECT_FALSE(decode_mit_command(f, r, cmd)) << "a special frame is not a command";
  }
  EXPECT_EQ(encode_mit_special(3, MitSpecial::kNone).len, 0) << "no frame a drive takes";
  EXPECT_EQ(mit_special(frame(1, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF})), MitSpecial::kNone);
  EXPECT_EQ(mit_special(frame(1, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE, 0xFC})), MitSpecial::kNone);
  EXPECT_EQ(mit_special(frame(1, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC})), MitSpecial::kNone) << "DLC 7";
  CanFrame fd = encode_mit_special(1, MitSpecial::kSetZero);
  fd.fd = true;
  EXPECT_EQ(mit_special(fd), MitSpecial::kNone);
}

TEST(MitCodec, CommandThatWouldPackAsSpecialFrameStaysACommand) {
  const MitRanges r = ak80_9();
  // Every field at its top, torque a few codes below: FF FF FF FF FF FF FF FE.
  const double t_code_ffe = mit_uint_to_float(0xFFE, -r.t_max_Nm, r.t_max_Nm, 12);
  const CanFrame f = encode_mit_command(1, r, {12.5, 50.0, 500.0, 5.0, t_code_ffe});
  EXPECT_EQ(mit_special(f), MitSpecial::kNone);
  EXPECT_EQ(bytes(f), (std::vector<int>{0xFF, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE}));
  const MitCommand c = decoded_command(f, r);
  EXPECT_NEAR(c.p_rad, 12.5, quantum(-12.5, 12.5, 16) * 1.001);
  EXPECT_EQ(c.t_Nm, t_code_ffe);
}

TEST(MitCodec, FloatToUintTruncatesAndClamps) {
  EXPECT_EQ(mit_float_to_uint(-12.5, -12.5, 12.5, 16), 0U);
  EXPECT_EQ(mit_float_to_uint(12.5, -12.5, 12.5, 16), 0xFFFFU);
  EXPECT_EQ(mit_float_to_uint(0.0, -50.0, 50.0, 12), 2047U) << "2047.5 truncates";
  EXPECT_EQ(mit_float_to_uint(20.0, 0.0, 500.0, 12), 163U) << "163.8 truncates";
  EXPECT_EQ(mit_float_to_uint(-1e300, -50.0, 50.0, 12), 0U);
  EXPECT_EQ(mit_float_to_uint(1e300, -50.0, 50.0, 12), 4095U);
  EXPECT_EQ(mit_float_to_uint(-kInf, -50.0, 50.0, 12), 0U);
  EXPECT_EQ(mit_float_to_uint(kInf, -50.0, 50.0, 12), 4095U);
  EXPECT_EQ(mit_float_to_uint(kNaN, -50.0, 50.0, 12), 2047U) << "the middle, as 0 in a symmetric range";
  EXPECT_EQ(mit_float_to_uint(kNaN, -12.5, 12.5, 16), 32767U);
  EXPECT_EQ(mit_uint_to_float(0, -50.0, 50.0, 12), -50.0);
  EXPECT_EQ(mit_uint_to_float(4095, -50.0, 50.0, 12), 50.0);
  EXPECT_EQ(mit_uint_to_float(0x1000 | 5, -50.0, 50.0, 12), mit_uint_to_float(5, -50.0, 50.0, 12))
      << "masked to 12 bits";
}

TEST(MitCodec, DecodedValuesReencodeToTheirCode) {
  // Plain truncation would turn a fraction of these into code - 1 (double
  // rounding), so that a simulated drive echoing a command drifts down.
  // Typical ranges, and the vehicle file's extremes (1e-3, 1e4).
  const double spans[][2] = {{-12.5, 12.5}, {-95.5, 95.5}, {-0.1, 0.1}, {0.0, 5.0},
                             {0.0, 500.0},  {-65.0, 65.0}, {-1e4, 1e4}, {0.0, 1e-3}};
  for (const auto& s : spans) {
    for (const int bits : {12, 16}) {
      const std::uint32_t max = (1U << bits) - 1U;
      for (std::uint32_t u = 0; u <= max; ++u)
        ASSERT_EQ(mit_float_to_uint(mit_uint_to_float(u, s[0], s[1], bits), s[0], s[1], bits), u)
            << s[0] << ".." << s[1] << " bits " << bits;
    }
  }
}

TEST(MitCodec, CommandRoundTripWithinOneQuantum) {
  const MitRanges r = ak80_9();
  const double qp = quantum(-12.5, 12.5, 16), qv = quantum(-50.0, 50.0, 12), qkp = quantum(0.0, 500.0, 12),
               qkd = quantum(0.0, 5.0, 12), qt = quantum(-18.0, 18.0, 12);
  for (int i = 0; i <= 1000; ++i) {
    const double a = static_cast<double>(i) / 1000.0;  // 0..1 across every range
    const MitCommand in{-12.5 + 25.0 * a, 50.0 - 100.0 * a, 500.0 * a, 5.0 * (1.0 - a), -18.0 + 36.0 * a};
    const CanFrame f = encode_mit_command(7, r, in);
    MitCommand out;
    ASSERT_TRUE(decode_mit_command(f, r, out)) << i;
    // Truncation: the decoded value is at most one code below, never above.
    EXPECT_LE(out.p_rad, in.p_rad + 1e-12);
    EXPECT_NEAR(out.p_rad, in.p_rad, qp) << i;
    EXPECT_NEAR(out.v_rad_s, in.v_rad_s, qv) << i;
    EXPECT_NEAR(out.kp_Nm_rad, in.kp_Nm_rad, qkp) << i;
    EXPECT_NEAR(out.kd_Nms_rad, in.kd_Nms_rad, qkd) << i;
    EXPECT_NEAR(out.t_Nm, in.t_Nm, qt) << i;
  }
}

TEST(MitCodec, ReplyRoundTripWithinOneQuantum) {
  MitRanges r = ak80_9();
  r.t_max_Nm = 65.0;  // AK10-9
  for (int i = 0; i <= 1000; ++i) {
    const double a = static_cast<double>(i) / 1000.0;
    MitReply in;
    in.drive_id = static_cast<std::uint8_t>(i);
    in.p_rad = 12.5 - 25.0 * a;
    in.v_rad_s = -50.0 + 100.0 * a;
    in.t_Nm = -65.0 + 130.0 * a;
    in.len = static_cast<std::uint8_t>(6 + i % 3);
    in.extra6 = static_cast<std::uint8_t>(i * 7);
    in.error = static_cast<std::uint8_t>(i % 7);
    MitReply out;
    ASSERT_TRUE(decode_mit_reply(encode_mit_reply(0, r, in), r, out)) << i;
    EXPECT_EQ(out.drive_id, in.drive_id);
    EXPECT_EQ(out.len, in.len);
    EXPECT_EQ(out.extra6, in.len >= 7 ? in.extra6 : 0);
    EXPECT_EQ(out.error, in.len == 8 ? in.error : 0);
    EXPECT_NEAR(out.p_rad, in.p_rad, quantum(-12.5, 12.5, 16)) << i;
    EXPECT_NEAR(out.v_rad_s, in.v_rad_s, quantum(-50.0, 50.0, 12)) << i;
    EXPECT_NEAR(out.t_Nm, in.t_Nm, quantum(-65.0, 65.0, 12)) << i;
  }
}

TEST(MitCodec, OutOfRangeValuesDoNotSpillIntoNeighbours) {
  const MitRanges r = ak80_9();
  const MitCommand base{1.0, -3.0, 20.0, 0.5, 1.5};
  const MitCommand ref = decoded_command(encode_mit_command(1, r, base), r);
  for (const double big : {1e9, -1e9, kInf, -kInf}) {
    for (int field = 0; field < 5; ++field) {
      MitCommand in = base;
      double* const fields[] = {&in.p_rad, &in.v_rad_s, &in.kp_Nm_rad, &in.kd_Nms_rad, &in.t_Nm};
      *fields[field] = big;
      const MitCommand out = decoded_command(encode_mit_command(1, r, in), r);
      const double got[] = {out.p_rad, out.v_rad_s, out.kp_Nm_rad, out.kd_Nms_rad, out.t_Nm};
      const double want[] = {ref.p_rad, ref.v_rad_s, ref.kp_Nm_rad, ref.kd_Nms_rad, ref.t_Nm};
      const double lo[] = {-12.5, -50.0, 0.0, 0.0, -18.0};
      const double hi[] = {12.5, 50.0, 500.0, 5.0, 18.0};
      for (int k = 0; k < 5; ++k) {
        if (k == field)
          EXPECT_EQ(got[k], big > 0 ? hi[k] : lo[k]) << "field " << field << " = " << big;
        else
          EXPECT_EQ(got[k], want[k]) << "field " << k << " changed by field " << field << " = " << big;
      }
    }
  }
  MitReply rep;
  rep.drive_id = 9;
  rep.p_rad = 1e9;
  rep.v_rad_s = -1e9;
  rep.t_Nm = 1e9;
  MitReply out;
  ASSERT_TRUE(decode_mit_reply(encode_mit_reply(0, r, rep), r, out));
  EXPECT_EQ(out.drive_id, 9);
  EXPECT_EQ(out.p_rad, 12.5);
  EXPECT_EQ(out.v_rad_s, -50.0);
  EXPECT_EQ(out.t_Nm, 18.0);
}

TEST(MitCodec, NaNGoesToTheMiddleAndGainsToZero) {
  const MitRanges r = ak80_9();
  const CanFrame f = encode_mit_command(1, r, {kNaN, kNaN, kNaN, kNaN, kNaN});
  const CanFrame zero = encode_mit_command(1, r, {0.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(bytes(f), bytes(zero));
  const MitCommand c = decoded_command(f, r);
  EXPECT_EQ(c.kp_Nm_rad, 0.0);
  EXPECT_EQ(c.kd_Nms_rad, 0.0);
  EXPECT_NEAR(c.p_rad, 0.0, quantum(-12.5, 12.5, 16));
  EXPECT_NEAR(c.v_rad_s, 0.0, quantum(-50.0, 50.0, 12));
  EXPECT_NEAR(c.t_Nm, 0.0, quantum(-18.0, 18.0, 12));
  MitReply rep;
  rep.p_rad = kNaN;
  rep.v_rad_s = kNaN;
  rep.t_Nm = kNaN;
  MitReply out;
  ASSERT_TRUE(decode_mit_reply(encode_mit_reply(0, r, rep), r, out));
  EXPECT_NEAR(out.p_rad, 0.0, quantum(-12.5, 12.5, 16));
  EXPECT_TRUE(std::isfinite(out.v_rad_s) && std::isfinite(out.t_Nm));
}

TEST(MitCodec, ReplyLengthsAndRefusedFrames) {
  const MitRanges r = ak80_9();
  MitReply out;
  ASSERT_TRUE(decode_mit_reply(frame(0, {0x02, 0x7A, 0xE0, 0x85, 0x16, 0xAA, 0x9C}), r, out));
  EXPECT_EQ(out.len, 7);
  EXPECT_EQ(out.extra6, 0x9C) << "Katz 2023: bus voltage code";
  EXPECT_EQ(out.error, 0);
  ASSERT_TRUE(decode_mit_reply(frame(0, {0x02, 0x7A, 0xE0, 0x85, 0x16, 0xAA, 0x1E, 0x02}), r, out));
  EXPECT_EQ(out.len, 8);
  EXPECT_EQ(out.extra6, 30);
  EXPECT_EQ(out.error, 2) << "CubeMars: over-current";
  ASSERT_TRUE(decode_mit_reply(frame(0x123, {0x05, 0, 0, 0, 0, 0}), r, out)) << "the caller filters ids";
  EXPECT_EQ(out.drive_id, 5);
  EXPECT_EQ(out.p_rad, -12.5);

  for (std::uint8_t len = 0; len < 6; ++len) {
    CanFrame f = frame(0, {1, 2, 3, 4, 5, 6, 7, 8});
    f.len = len;
    EXPECT_FALSE(decode_mit_reply(f, r, out)) << "DLC " << int{len};
  }
  const CanFrame good = frame(0, {0x01, 0x7A, 0xE0, 0x85, 0x16, 0xAA});
  CanFrame fd = good;
  fd.fd = true;
  CanFrame ext = good;
  ext.extended = true;
  CanFrame err = good;
  err.error = true;
  EXPECT_FALSE(decode_mit_reply(fd, r, out));
  EXPECT_FALSE(decode_mit_reply(ext, r, out));
  EXPECT_FALSE(decode_mit_reply(err, r, out));
}

TEST(MitCodec, ReplyLengthIsClampedWhenEncoding) {
  const MitRanges r = ak80_9();
  MitReply in;
  in.extra6 = 0x11;
  in.error = 0x22;
  in.len = 3;
  EXPECT_EQ(encode_mit_reply(0, r, in).len, 6);
  in.len = 200;
  const CanFrame f = encode_mit_reply(0, r, in);
  EXPECT_EQ(f.len, 8);
  EXPECT_FALSE(f.fd);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.data[6], 0x11);
  EXPECT_EQ(f.data[7], 0x22);
  in.len = 6;
  const CanFrame six = encode_mit_reply(0, r, in);
  EXPECT_EQ(six.data[6], 0) << "extra bytes stay out of a short reply";
  EXPECT_EQ(six.data[7], 0);
}

TEST(MitCodec, ReplyReadsNothingPastLen) {
  const MitRanges r = ak80_9();
  for (std::uint8_t len = 6; len <= 8; ++len) {
    CanFrame a = frame(0, {0x01, 0x7A, 0xE0, 0x85, 0x16, 0xAA, 0x1E, 0x03});
    a.len = len;
    CanFrame b = a;
    for (std::size_t i = len; i < a.data.size(); ++i) {
      a.data[i] = 0x00;
      b.data[i] = 0xFF;
    }
    MitReply x, y;
    ASSERT_TRUE(decode_mit_reply(a, r, x));
    ASSERT_TRUE(decode_mit_reply(b, r, y));
    EXPECT_EQ(x.drive_id, y.drive_id);
    EXPECT_EQ(x.p_rad, y.p_rad);
    EXPECT_EQ(x.v_rad_s, y.v_rad_s);
    EXPECT_EQ(x.t_Nm, y.t_Nm);
    EXPECT_EQ(x.len, y.len);
    EXPECT_EQ(x.extra6, y.extra6) << "DLC " << int{len};
    EXPECT_EQ(x.error, y.error) << "DLC " << int{len};
  }
}

TEST(MitCodec, CommandNeedsAClassicalEightByteFrame) {
  const MitRanges r = ak80_9();
  const CanFrame good = encode_mit_command(1, r, {1.0, 0.0, 20.0, 0.5, 1.5});
  MitCommand out;
  ASSERT_TRUE(decode_mit_command(good, r, out));
  for (std::uint8_t len = 0; len < 8; ++len) {
    CanFrame f = good;
    f.len = len;
    EXPECT_FALSE(decode_mit_command(f, r, out)) << "DLC " << int{len};
  }
  CanFrame fd = good;
  fd.fd = true;
  CanFrame ext = good;
  ext.extended = true;
  CanFrame err = good;
  err.error = true;
  EXPECT_FALSE(decode_mit_command(fd, r, out));
  EXPECT_FALSE(decode_mit_command(ext, r, out));
  EXPECT_FALSE(decode_mit_command(err, r, out));
  // Decoding a decoded command's encoding gives the same frame: the
  // simulated drive end and the host agree on every code.
  expect_same(decoded_command(encode_mit_command(1, r, out), r), out);
  EXPECT_EQ(bytes(encode_mit_command(1, r, out)), bytes(good));
}

}  // namespace
}  // namespace tandem::drivers
