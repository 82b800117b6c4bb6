#include "drivers/motor/moteus_codec.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>

namespace tandem::drivers {
namespace {

// Opcodes (can.md); writes, reads and replies carry a count in the low 2 bits
// (0: a varuint count follows) and the value type in bits 3..2.
constexpr std::uint8_t kWrite = 0x00;
constexpr std::uint8_t kRead = 0x10;
constexpr std::uint8_t kReply = 0x20;
constexpr std::uint8_t kWriteError = 0x30;
constexpr std::uint8_t kReadError = 0x31;
constexpr std::uint8_t kNop = 0x50;
enum Type : std::uint8_t { kInt8 = 0, kInt16 = 1, kInt32 = 2, kFloat = 3 };
constexpr std::uint8_t op(std::uint8_t kind, Type t, std::uint8_t count) noexcept {
  return static_cast<std::uint8_t>(kind | t << 2 | count);
}
constexpr std::size_t kTypeBytes[] = {1, 2, 4, 4};
constexpr int kVaruintMaxBytes = 5;

// No mode or fault code is above 127: a value that is not one of them (out
// of range, fractional, a NaN written as a mode) reads as this one, which
// the caller treats as neither stopped nor running.
constexpr std::uint8_t kUnknownEnum = 127;

// The physical value of one LSB of each integer type (registers.md "Mappings").
struct Lsb {
  double int8, int16, int32;
};
constexpr Lsb kPlain{1.0, 1.0, 1.0};  // mode, fault
constexpr Lsb kPositionLsb_rev{0.01, 0.0001, 0.00001};
constexpr Lsb kVelocityLsb_rev_s{0.1, 0.00025, 0.00001};
constexpr Lsb kTorqueLsb_Nm{0.5, 0.01, 0.001};
constexpr Lsb kTimeLsb_s{0.01, 0.001, 0.000001};
constexpr Lsb kScaleLsb{1.0 / 127.0, 1.0 / 32767.0, 1.0 / 2147483647.0};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One write, read or reply subframe, or an error subframe (reg, error number in count).
struct Subframe {
  std::uint8_t kind = 0;  ///< kWrite, kRead, kReply, kWriteError, kReadError
  Type type = kInt8;
  std::uint64_t reg = 0, count = 0;
  std::size_t values_at = 0;  ///< first value's byte (writes and replies)
};

/// Walks a payload's subframes, never past f.len.
class Cursor {
 public:
  enum class Step { kSubframe, kEnd, kBad };
  explicit Cursor(const CanFrame& f) noexcept : f_(f), len_(std::min<std::size_t>(f.len, f.data.size())) {}

  Step next(Subframe& s) noexcept {
    // Padding is usually trailing, but a NOP is a subframe like any other.
    while (pos_ < len_ && f_.data[pos_] == kNop) ++pos_;
    if (pos_ >= len_) return Step::kEnd;
    const std::uint8_t code = f_.data[pos_++];
    if (code == kWriteError || code == kReadError) {
      s.kind = code;
      return varuint(s.reg) && varuint(s.count) ? Step::kSubframe : Step::kBad;
    }
    if (code >= kWriteError) return Step::kBad;  // stream tunnels and unknown opcodes
    s.kind = static_cast<std::uint8_t>(code & 0xF0U);
    s.type = static_cast<Type>((code >> 2) & 0x03U);
    s.count = code & 0x03U;
    if (s.count == 0 && !varuint(s.count)) return Step::kBad;
    if (!varuint(s.reg)) return Step::kBad;
    if (s.kind == kRead) return Step::kSubframe;
    s.values_at = pos_;
    const std::uint64_t bytes = s.count * kTypeBytes[s.type];  // count < 2^35: no overflow
    if (bytes > len_ - pos_) return Step::kBad;
    pos_ += static_cast<std::size_t>(bytes);
    return Step::kSubframe;
  }

  /// Value `i` of a write or reply subframe in physical units: NaN for the
  /// integer types' NaN code (their most negative value).
  [[nodiscard]] double value(const Subframe& s, std::uint64_t i, const Lsb& lsb) const noexcept {
    const std::size_t at = s.values_at + static_cast<std::size_t>(i) * kTypeBytes[s.type];
    std::uint32_t u = 0;
    for (std::size_t b = 0; b < kTypeBytes[s.type]; ++b) u |= std::uint32_t{f_.data[at + b]} << (8U * b);
    switch (s.type) {
      case kInt8: {
        const auto v = static_cast<std::int8_t>(u);
        return v == std::numeric_limits<std::int8_t>::min() ? kNaN : static_cast<double>(v) * lsb.int8;
      }
      case kInt16: {
        const auto v = static_cast<std::int16_t>(u);
        return v == std::numeric_limits<std::int16_t>::min() ? kNaN : static_cast<double>(v) * lsb.int16;
      }
      case kInt32: {
        const auto v = static_cast<std::int32_t>(u);
        return v == std::numeric_limits<std::int32_t>::min() ? kNaN : static_cast<double>(v) * lsb.int32;
      }
      case kFloat:
        break;
    }
    return static_cast<double>(std::bit_cast<float>(u));
  }

 private:
  bool varuint(std::uint64_t& v) noexcept {
    v = 0;
    for (int i = 0; i < kVaruintMaxBytes; ++i) {
      if (pos_ >= len_) return false;
      const std::uint8_t b = f_.data[pos_++];
      v |= std::uint64_t{b & 0x7FU} << (7 * i);
      if ((b & 0x80U) == 0) return true;
    }
    return false;
  }

  const CanFrame& f_;
  std::size_t len_;
  std::size_t pos_ = 0;
};

std::uint8_t to_enum(double v) noexcept {
  return v >= 0.0 && v <= kUnknownEnum && v == std::floor(v) ? static_cast<std::uint8_t>(v) : kUnknownEnum;
}

/// A drive end acts on finite values and on NaN ("unset"); an infinity is no
/// more meaningful to it than NaN.
double finite_or_nan(double v) noexcept {
  return std::isfinite(v) ? v : kNaN;
}

bool reads(const Subframe& s, std::uint16_t reg) noexcept {
  return reg >= s.reg && reg - s.reg < s.count;
}

class Writer {
 public:
  explicit Writer(CanFrame& f) noexcept : f_(f) {}
  // The encoders' fixed contents are at most 29 bytes: no bound check needed.
  void u8(unsigned b) noexcept { f_.data[n_++] = static_cast<std::uint8_t>(b & 0xFFU); }
  void reg(std::uint16_t r) noexcept {
    for (; r >= 0x80U; r = static_cast<std::uint16_t>(r >> 7)) u8((r & 0x7FU) | 0x80U);
    u8(r);
  }
  void f32(double v) noexcept {
    // Converting a finite double beyond float's range is undefined; the drive saturates anyway.
    constexpr auto kMax = static_cast<double>(std::numeric_limits<float>::max());
    const auto bits =
        std::bit_cast<std::uint32_t>(static_cast<float>(std::isfinite(v) ? std::clamp(v, -kMax, kMax) : v));
    for (unsigned b = 0; b < 4; ++b) u8(bits >> (8U * b));
  }
  /// int16 of v / lsb, rounded and saturated to +-32767: never the NaN code
  /// (-32768), which a NaN v is written as.
  void i16(double v, double lsb) noexcept {
    const auto raw = std::isnan(v)
                         ? std::int16_t{-32768}
                         : static_cast<std::int16_t>(std::clamp(std::round(v / lsb), -32767.0, 32767.0));
    const auto bits = static_cast<std::uint16_t>(raw);
    u8(bits);
    u8(bits >> 8U);
  }
  void pad() noexcept {
    f_.len = dlc_to_len(fd_len_to_dlc(n_), true);
    while (n_ < f_.len) u8(kNop);
  }

 private:
  CanFrame& f_;
  std::uint8_t n_ = 0;
};

}  // namespace

CanFrame encode_moteus_command(std::uint8_t source, std::uint8_t dest, const MoteusCommand& c) noexcept {
  CanFrame f;
  f.id = moteus_request_id(source, dest, c.query);
  f.extended = true;
  f.fd = true;
  f.brs = true;
  Writer w(f);
  w.u8(op(kWrite, kInt8, 1));  // the mode first: registers.md requires it before other command registers
  w.reg(moteus_reg::kMode);
  w.u8(c.run ? moteus_mode::kPosition : moteus_mode::kStopped);
  if (c.run) {
    // kp and kd scale default to 1 in every frame that does not write them: 0 makes it pure torque.
    // int16 (0.01 N m, 1 ms), not float: 8 bytes less per drive and cycle
    // (the bus-load proof of docs/can.md fits three drives per bus with it).
    w.u8(op(kWrite, kInt16, 3));
    w.reg(moteus_reg::kFeedforwardTorque);
    w.i16(std::isfinite(c.ff_torque_Nm) ? c.ff_torque_Nm : 0.0,
          kTorqueLsb_Nm.int16);  // a NaN would reach the PWM
    w.i16(0.0, kScaleLsb.int16);
    w.i16(0.0, kScaleLsb.int16);
    w.u8(op(kWrite, kInt16, 1));
    w.reg(moteus_reg::kWatchdogTimeout);
    w.i16(c.watchdog_s, kTimeLsb_s.int16);
  }
  if (c.query) {
    w.u8(op(kRead, kInt8, 1));
    w.reg(moteus_reg::kMode);
    w.u8(op(kRead, kFloat, 3));
    w.reg(moteus_reg::kPosition);
    w.u8(op(kRead, kInt8, 1));
    w.reg(moteus_reg::kFault);
  }
  w.pad();
  return f;
}

bool decode_moteus_reply(const CanFrame& f, std::uint8_t source, std::uint8_t& servo,
                         MoteusState& out) noexcept {
  // Bit 15 marks a request; bit 7 is the destination's eighth bit, which no host id has.
  if (f.error || (f.id & 0x80FFU) != (source & 0x7FU)) return false;
  MoteusState st;
  const auto take = [&st](double v, double& field, std::uint8_t bit) noexcept {
    if (!std::isfinite(v)) return;
    field = v;
    st.has = static_cast<std::uint8_t>(st.has | bit);
  };
  const auto take_enum = [&st](double v, std::uint8_t& field, std::uint8_t bit) noexcept {
    if (std::isnan(v)) return;
    field = to_enum(v);
    st.has = static_cast<std::uint8_t>(st.has | bit);
  };
  bool any_reply = false;
  Cursor cur(f);
  Subframe s;
  for (Cursor::Step step; (step = cur.next(s)) != Cursor::Step::kEnd;) {
    if (step == Cursor::Step::kBad) return false;
    if (s.kind == kWriteError || s.kind == kReadError) continue;
    if (s.kind != kReply) return false;
    any_reply = true;
    for (std::uint64_t i = 0; i < s.count; ++i) {
      switch (s.reg + i) {
        case moteus_reg::kMode:
          take_enum(cur.value(s, i, kPlain), st.mode, MoteusState::kHasMode);
          break;
        case moteus_reg::kPosition:
          take(cur.value(s, i, kPositionLsb_rev), st.position_rev, MoteusState::kHasPosition);
          break;
        case moteus_reg::kVelocity:
          take(cur.value(s, i, kVelocityLsb_rev_s), st.velocity_rev_s, MoteusState::kHasVelocity);
          break;
        case moteus_reg::kTorque:
          take(cur.value(s, i, kTorqueLsb_Nm), st.torque_Nm, MoteusState::kHasTorque);
          break;
        case moteus_reg::kFault:
          take_enum(cur.value(s, i, kPlain), st.fault, MoteusState::kHasFault);
          break;
        default:
          break;
      }
    }
  }
  if (!any_reply) return false;
  servo = static_cast<std::uint8_t>((f.id >> 8) & 0x7FU);
  out = st;
  return true;
}

bool decode_moteus_request(const CanFrame& f, MoteusRequest& out) noexcept {
  if (f.error || (f.id & 0x80U) != 0) return false;
  MoteusRequest q;
  q.source = static_cast<std::uint8_t>((f.id >> 8) & 0x7FU);
  q.dest = static_cast<std::uint8_t>(f.id & 0x7FU);
  q.reply = (f.id & 0x8000U) != 0;
  Cursor cur(f);
  Subframe s;
  for (Cursor::Step step; (step = cur.next(s)) != Cursor::Step::kEnd;) {
    if (step == Cursor::Step::kBad) return false;
    if (s.kind == kRead) {
      if (reads(s, moteus_reg::kMode)) q.reads |= MoteusState::kHasMode;
      if (reads(s, moteus_reg::kPosition)) q.reads |= MoteusState::kHasPosition;
      if (reads(s, moteus_reg::kVelocity)) q.reads |= MoteusState::kHasVelocity;
      if (reads(s, moteus_reg::kTorque)) q.reads |= MoteusState::kHasTorque;
      if (reads(s, moteus_reg::kFault)) q.reads |= MoteusState::kHasFault;
      continue;
    }
    if (s.kind != kWrite) return false;  // replies and errors come from drives
    for (std::uint64_t i = 0; i < s.count; ++i) {
      switch (s.reg + i) {
        case moteus_reg::kMode:
          q.writes_mode = true;
          q.mode = to_enum(cur.value(s, i, kPlain));
          break;
        case moteus_reg::kFeedforwardTorque:
          q.writes_ff_torque = true;
          q.ff_torque_Nm = finite_or_nan(cur.value(s, i, kTorqueLsb_Nm));
          break;
        case moteus_reg::kKpScale:
          q.kp_scale = finite_or_nan(cur.value(s, i, kScaleLsb));
          break;
        case moteus_reg::kKdScale:
          q.kd_scale = finite_or_nan(cur.value(s, i, kScaleLsb));
          break;
        case moteus_reg::kWatchdogTimeout:
          q.writes_watchdog = true;
          q.watchdog_s = finite_or_nan(cur.value(s, i, kTimeLsb_s));
          break;
        default:
          break;
      }
    }
  }
  out = q;
  return true;
}

CanFrame encode_moteus_reply(std::uint8_t servo, std::uint8_t source, const MoteusState& s) noexcept {
  CanFrame f;
  f.id = moteus_reply_id(servo, source);
  f.extended = f.id > 0x7FFU;
  f.fd = true;
  f.brs = true;
  Writer w(f);
  if ((s.has & MoteusState::kHasMode) != 0) {
    w.u8(op(kReply, kInt8, 1));
    w.reg(moteus_reg::kMode);
    w.u8(s.mode);
  }
  constexpr std::uint8_t kMotion =
      MoteusState::kHasPosition | MoteusState::kHasVelocity | MoteusState::kHasTorque;
  if ((s.has & kMotion) == kMotion) {
    w.u8(op(kReply, kFloat, 3));
    w.reg(moteus_reg::kPosition);
    w.f32(s.position_rev);
    w.f32(s.velocity_rev_s);
    w.f32(s.torque_Nm);
  } else {
    const auto one = [&w, &s](std::uint8_t bit, std::uint16_t reg, double v) noexcept {
      if ((s.has & bit) == 0) return;
      w.u8(op(kReply, kFloat, 1));
      w.reg(reg);
      w.f32(v);
    };
    one(MoteusState::kHasPosition, moteus_reg::kPosition, s.position_rev);
    one(MoteusState::kHasVelocity, moteus_reg::kVelocity, s.velocity_rev_s);
    one(MoteusState::kHasTorque, moteus_reg::kTorque, s.torque_Nm);
  }
  if ((s.has & MoteusState::kHasFault) != 0) {
    w.u8(op(kReply, kInt8, 1));
    w.reg(moteus_reg::kFault);
    w.u8(s.fault);
  }
  w.pad();
  return f;
}

}  // namespace tandem::drivers
