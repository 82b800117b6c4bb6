#include "drivers/motor/mit_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace tandem::drivers {
namespace {

constexpr int kPositionBits = 16;
constexpr int kFieldBits = 12;  // velocity, kp, kd, torque
constexpr std::uint8_t kSpecialFill = 0xFF;

// The firmware truncates; a decoded value then re-encodes to its own code
// only if the double rounding of (x - lo) * max / (hi - lo), a few 1e-12 of
// a code below it at 16 bits, is forgiven. A millionth of a code moves no
// value a drive or host would tell apart.
constexpr double kSnapCodes = 1e-6;

std::uint32_t code_max(int bits) noexcept {
  return (std::uint32_t{1} << std::clamp(bits, 1, 16)) - 1U;
}

bool classical_standard(const CanFrame& f) noexcept {
  return !f.fd && !f.extended && !f.error;
}

bool is_special(const CanFrame& f) noexcept {
  if (!classical_standard(f) || f.len != 8) return false;
  for (std::size_t i = 0; i < 7; ++i)
    if (f.data[i] != kSpecialFill) return false;
  const std::uint8_t b7 = f.data[7];
  return b7 == static_cast<std::uint8_t>(MitSpecial::kEnterMotorMode) ||
         b7 == static_cast<std::uint8_t>(MitSpecial::kExitMotorMode) ||
         b7 == static_cast<std::uint8_t>(MitSpecial::kSetZero);
}

std::uint8_t byte(std::uint32_t v) noexcept {
  return static_cast<std::uint8_t>(v & 0xFFU);
}

// Gains have no middle: a NaN gain must not become half the stiffness.
double gain_or_zero(double k) noexcept {
  return std::isnan(k) ? 0.0 : k;
}

void pack_command(CanFrame& f, std::uint32_t p, std::uint32_t v, std::uint32_t kp, std::uint32_t kd,
                  std::uint32_t t) noexcept {
  f.data[0] = byte(p >> 8);
  f.data[1] = byte(p);
  f.data[2] = byte(v >> 4);
  f.data[3] = byte(((v & 0xFU) << 4) | (kp >> 8));
  f.data[4] = byte(kp);
  f.data[5] = byte(kd >> 4);
  f.data[6] = byte(((kd & 0xFU) << 4) | (t >> 8));
  f.data[7] = byte(t);
}

}  // namespace

std::uint32_t mit_float_to_uint(double x, double lo, double hi, int bits) noexcept {
  const std::uint32_t max = code_max(bits);
  if (std::isnan(x)) return max / 2U;
  // fmin/fmax, not std::clamp: a range with lo > hi must not be undefined behaviour.
  const double codes =
      (std::fmin(std::fmax(x, lo), hi) - lo) * static_cast<double>(max) / (hi - lo) + kSnapCodes;
  // Also catches a range that is empty or not finite (codes NaN or inf).
  if (!(codes > 0.0)) return 0U;
  if (codes >= static_cast<double>(max)) return max;
  return static_cast<std::uint32_t>(codes);
}

double mit_uint_to_float(std::uint32_t u, double lo, double hi, int bits) noexcept {
  const std::uint32_t max = code_max(bits);
  const double x = static_cast<double>(u & max) * (hi - lo) / static_cast<double>(max) + lo;
  // Rounding may overshoot the ends by an ulp; callers rely on |x| <= max.
  return std::fmin(std::fmax(x, lo), hi);
}

CanFrame encode_mit_command(std::uint8_t id, const MitRanges& r, const MitCommand& c) noexcept {
  CanFrame f;
  f.id = id;
  f.len = 8;
  std::uint32_t p = mit_float_to_uint(c.p_rad, -r.p_max_rad, r.p_max_rad, kPositionBits);
  const std::uint32_t v = mit_float_to_uint(c.v_rad_s, -r.v_max_rad_s, r.v_max_rad_s, kFieldBits);
  const std::uint32_t kp = mit_float_to_uint(gain_or_zero(c.kp_Nm_rad), 0.0, r.kp_max_Nm_rad, kFieldBits);
  const std::uint32_t kd = mit_float_to_uint(gain_or_zero(c.kd_Nms_rad), 0.0, r.kd_max_Nms_rad, kFieldBits);
  const std::uint32_t t = mit_float_to_uint(c.t_Nm, -r.t_max_Nm, r.t_max_Nm, kFieldBits);
  pack_command(f, p, v, kp, kd, t);
  // Every field at the top of its range packs into FF..FF FC/FD/FE, which
  // the drive would execute as enter/exit motor mode or set zero: one
  // position code less is the smallest change that keeps it a command.
  if (is_special(f)) {
    --p;
    pack_command(f, p, v, kp, kd, t);
  }
  return f;
}

bool decode_mit_command(const CanFrame& f, const MitRanges& r, MitCommand& out) noexcept {
  if (!classical_standard(f) || f.len != 8 || is_special(f)) return false;
  const std::uint32_t p = (std::uint32_t{f.data[0]} << 8) | f.data[1];
  const std::uint32_t v = (std::uint32_t{f.data[2]} << 4) | (std::uint32_t{f.data[3]} >> 4);
  const std::uint32_t kp = ((std::uint32_t{f.data[3]} & 0xFU) << 8) | f.data[4];
  const std::uint32_t kd = (std::uint32_t{f.data[5]} << 4) | (std::uint32_t{f.data[6]} >> 4);
  const std::uint32_t t = ((std::uint32_t{f.data[6]} & 0xFU) << 8) | f.data[7];
  out.p_rad = mit_uint_to_float(p, -r.p_max_rad, r.p_max_rad, kPositionBits);
  out.v_rad_s = mit_uint_to_float(v, -r.v_max_rad_s, r.v_max_rad_s, kFieldBits);
  out.kp_Nm_rad = mit_uint_to_float(kp, 0.0, r.kp_max_Nm_rad, kFieldBits);
  out.kd_Nms_rad = mit_uint_to_float(kd, 0.0, r.kd_max_Nms_rad, kFieldBits);
  out.t_Nm = mit_uint_to_float(t, -r.t_max_Nm, r.t_max_Nm, kFieldBits);
  return true;
}

CanFrame encode_mit_special(std::uint8_t id, MitSpecial s) noexcept {
  CanFrame f;
  f.id = id;
  if (s == MitSpecial::kNone) return f;
  f.len = 8;
  for (std::size_t i = 0; i < 7; ++i) f.data[i] = kSpecialFill;
  f.data[7] = static_cast<std::uint8_t>(s);
  return f;
}

MitSpecial mit_special(const CanFrame& f) noexcept {
  return is_special(f) ? static_cast<MitSpecial>(f.data[7]) : MitSpecial::kNone;
}

CanFrame encode_mit_reply(std::uint8_t host_id, const MitRanges& r, const MitReply& reply) noexcept {
  CanFrame f;
  f.id = host_id;
  f.len = std::clamp<std::uint8_t>(reply.len, 6, 8);
  const std::uint32_t p = mit_float_to_uint(reply.p_rad, -r.p_max_rad, r.p_max_rad, kPositionBits);
  const std::uint32_t v = mit_float_to_uint(reply.v_rad_s, -r.v_max_rad_s, r.v_max_rad_s, kFieldBits);
  const std::uint32_t t = mit_float_to_uint(reply.t_Nm, -r.t_max_Nm, r.t_max_Nm, kFieldBits);
  f.data[0] = reply.drive_id;
  f.data[1] = byte(p >> 8);
  f.data[2] = byte(p);
  f.data[3] = byte(v >> 4);
  f.data[4] = byte(((v & 0xFU) << 4) | (t >> 8));
  f.data[5] = byte(t);
  if (f.len >= 7) f.data[6] = reply.extra6;
  if (f.len == 8) f.data[7] = reply.error;
  return f;
}

bool decode_mit_reply(const CanFrame& f, const MitRanges& r, MitReply& out) noexcept {
  if (!classical_standard(f) || f.len < 6 || f.len > 8) return false;
  const std::uint32_t p = (std::uint32_t{f.data[1]} << 8) | f.data[2];
  const std::uint32_t v = (std::uint32_t{f.data[3]} << 4) | (std::uint32_t{f.data[4]} >> 4);
  const std::uint32_t t = ((std::uint32_t{f.data[4]} & 0xFU) << 8) | f.data[5];
  out.drive_id = f.data[0];
  out.p_rad = mit_uint_to_float(p, -r.p_max_rad, r.p_max_rad, kPositionBits);
  out.v_rad_s = mit_uint_to_float(v, -r.v_max_rad_s, r.v_max_rad_s, kFieldBits);
  out.t_Nm = mit_uint_to_float(t, -r.t_max_Nm, r.t_max_Nm, kFieldBits);
  out.len = f.len;
  out.extra6 = f.len >= 7 ? f.data[6] : std::uint8_t{0};
  out.error = f.len == 8 ? f.data[7] : std::uint8_t{0};
  return true;
}

}  // namespace tandem::drivers
