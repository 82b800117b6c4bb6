#pragma once
// A walk over an LCM datagram's wire format before lcm-gen's decoder sees
// it. The generated decoder trusts a string's length field: INT32_MIN passes
// its bounds check and then overflows (`len - 1`, found by fuzz_gains_request),
// and a string with a NUL inside decodes whole but is encoded only up to the
// NUL, while getEncodedSize() counts all of it, so echoing it in an ack
// published uninitialized heap bytes. Every string is checked here: a length
// in 1..remaining, NUL-terminated, no NUL inside. Header-only: the gains and
// the team decoders use it.
#include <cstddef>
#include <cstdint>

namespace tandem::gains {

class LcmWire {
 public:
  LcmWire(const void* data, std::size_t size) noexcept
      : p_(static_cast<const std::uint8_t*>(data)), size_(size) {}

  [[nodiscard]] bool skip(std::size_t n) noexcept {
    if (n > size_ - pos_) return false;
    pos_ += n;
    return true;
  }
  [[nodiscard]] bool i16(std::int16_t& v) noexcept {
    if (2 > size_ - pos_) return false;
    v = static_cast<std::int16_t>(static_cast<std::uint16_t>((p_[pos_] << 8) | p_[pos_ + 1]));
    pos_ += 2;
    return true;
  }
  /// One string; false for a bad length, no terminating NUL, or a NUL inside.
  [[nodiscard]] bool string() noexcept {
    if (4 > size_ - pos_) return false;
    const std::uint32_t u = (std::uint32_t{p_[pos_]} << 24) | (std::uint32_t{p_[pos_ + 1]} << 16) |
                            (std::uint32_t{p_[pos_ + 2]} << 8) | std::uint32_t{p_[pos_ + 3]};
    pos_ += 4;
    if (u == 0 || u > 0x7FFF'FFFFU || u > size_ - pos_) return false;
    for (std::size_t i = 0; i + 1 < u; ++i)
      if (p_[pos_ + i] == 0) return false;
    if (p_[pos_ + u - 1] != 0) return false;
    pos_ += u;
    return true;
  }
  [[nodiscard]] bool at_end() const noexcept { return pos_ == size_; }

 private:
  const std::uint8_t* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace tandem::gains
