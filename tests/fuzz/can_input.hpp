#pragma once
// Received CAN frames from a fuzz input, as a bus hands them to a decoder:
// payload length <= 8 (classical) or <= 64 (FD), as SocketCanBus::from_wire
// and SimBus guarantee. One frame record is
//   [sel u8] [id u32 LE, only if sel & kExplicitId] [len u8] [len payload bytes]
// sel: kExplicitId, kFd, kExtended (explicit ids only), kError; without an
// explicit id the low nibble picks one of the ids the decoder listens to,
// so that mutations mostly stay on frames it does not drop at once.
// write_frame() is the inverse, for seeds built with the real encoders.
#include <cstdint>
#include <span>
#include <vector>

#include "drivers/can/frame.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace tandem::fuzz {

namespace frame_sel {
inline constexpr std::uint8_t kExplicitId = 0x80;
inline constexpr std::uint8_t kFd = 0x40;
inline constexpr std::uint8_t kExtended = 0x20;
inline constexpr std::uint8_t kError = 0x10;
}  // namespace frame_sel

/// Bytes past `len` hold `poison`: a decoder that reads them gives
/// different results for different poison (see same_beyond_len checks).
inline drivers::CanFrame read_frame(FuzzInput& in, std::span<const std::uint32_t> ids,
                                    std::uint8_t poison = 0) noexcept {
  namespace sel = frame_sel;
  drivers::CanFrame f;
  const std::uint8_t s = in.u8();
  f.fd = (s & sel::kFd) != 0;
  f.brs = f.fd;
  f.error = (s & sel::kError) != 0;
  if ((s & sel::kExplicitId) != 0 || ids.empty()) {
    f.extended = (s & sel::kExtended) != 0;
    f.id = in.u32() & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
  } else {
    f.id = ids[(s & 0x0FU) % ids.size()];
    f.extended = f.id > 0x7FFU;
  }
  f.len = static_cast<std::uint8_t>(in.u8() % (f.fd ? 65U : 9U));
  for (std::size_t i = 0; i < f.data.size(); ++i) f.data[i] = i < f.len ? in.u8() : poison;
  return f;
}

/// The frame with another poison past its payload.
inline drivers::CanFrame repoisoned(drivers::CanFrame f, std::uint8_t poison) noexcept {
  for (std::size_t i = f.len; i < f.data.size(); ++i) f.data[i] = poison;
  return f;
}

/// Appends `f` as one record with an explicit id (inverse of read_frame).
inline void write_frame(std::vector<std::uint8_t>& out, const drivers::CanFrame& f) {
  namespace sel = frame_sel;
  std::uint8_t s = sel::kExplicitId;
  if (f.fd) s |= sel::kFd;
  if (f.extended) s |= sel::kExtended;
  if (f.error) s |= sel::kError;
  out.push_back(s);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>((f.id >> (8 * i)) & 0xFFU));
  out.push_back(f.len);
  for (std::size_t i = 0; i < f.len && i < f.data.size(); ++i) out.push_back(f.data[i]);
}

}  // namespace tandem::fuzz
