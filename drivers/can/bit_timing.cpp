#include "drivers/can/bit_timing.hpp"

#include <array>

namespace tandem::drivers {
namespace {

// SOF + 29-bit id + control + 64 data bytes + CRC stays below this.
constexpr std::uint32_t kMaxBits = 640;

class BitWriter {
 public:
  void put(std::uint32_t value, std::uint32_t nbits) noexcept {
    for (std::uint32_t i = nbits; i-- > 0;) bits_[n_++] = static_cast<std::uint8_t>((value >> i) & 1U);
  }
  [[nodiscard]] const std::uint8_t* data() const noexcept { return bits_.data(); }
  [[nodiscard]] std::uint32_t size() const noexcept { return n_; }

 private:
  std::array<std::uint8_t, kMaxBits> bits_{};
  std::uint32_t n_ = 0;
};

// Dynamic stuffing: after five equal bits the transmitter inserts one of the
// opposite value, which itself starts the next run. Returns the number of
// stuff bits and how many follow a bit with index < split (FD: before BRS;
// a stuff bit after BRS is sent after the switch to the data bitrate).
struct StuffCount {
  std::uint32_t total = 0;
  std::uint32_t before_split = 0;
};
StuffCount count_stuff_bits(const std::uint8_t* bits, std::uint32_t n, std::uint32_t split,
                            bool stuff_after_last) noexcept {
  StuffCount c;
  std::uint8_t last = 2;
  std::uint32_t run = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (bits[i] == last) {
      ++run;
    } else {
      last = bits[i];
      run = 1;
    }
    if (run == 5) {
      if (i + 1 == n && !stuff_after_last) break;
      ++c.total;
      if (i < split) ++c.before_split;
      last = static_cast<std::uint8_t>(1U - last);
      run = 1;
    }
  }
  return c;
}

// FD: the stuff count (4 bits) and CRC are stuffed at fixed positions: one
// bit before the stuff count and then after every fourth bit.
constexpr std::uint32_t fd_crc_field_bits(std::uint8_t len) noexcept {
  const std::uint32_t crc_len = len > 16 ? 21 : 17;
  const std::uint32_t payload = 4 + crc_len;
  const std::uint32_t fixed_stuff = 1 + (payload - 1) / 4;
  return payload + fixed_stuff;
}
constexpr std::uint32_t fd_crc_fixed_stuff(std::uint8_t len) noexcept {
  const std::uint32_t crc_len = len > 16 ? 21 : 17;
  return 1 + (4 + crc_len - 1) / 4;
}

// CRC delimiter, ACK slot, ACK delimiter, EOF (7), IFS (3): never stuffed.
constexpr std::uint32_t kTrailerBits = 1 + 1 + 1 + 7 + kIfsBits;

// Header bits up to and including DLC; the split index is the last bit at
// the nominal rate (BRS) for FD.
void write_header(BitWriter& w, const CanFrame& f, std::uint8_t dlc, std::uint32_t& brs_index) noexcept {
  w.put(0, 1);  // SOF
  if (f.extended) {
    w.put((f.id >> 18) & 0x7FFU, 11);
    w.put(1, 1);  // SRR
    w.put(1, 1);  // IDE
    w.put(f.id & 0x3FFFFU, 18);
  } else {
    w.put(f.id & 0x7FFU, 11);
  }
  if (f.fd) {
    w.put(0, 1);                   // RRS
    if (!f.extended) w.put(0, 1);  // IDE
    w.put(1, 1);                   // FDF
    w.put(0, 1);                   // res
    w.put(f.brs ? 1U : 0U, 1);
    brs_index = w.size() - 1;
    w.put(0, 1);  // ESI: error-active transmitter
  } else {
    w.put(0, 1);  // RTR: data frame
    if (!f.extended)
      w.put(0, 1);  // IDE
    else
      w.put(0, 1);  // r1
    w.put(0, 1);    // r0
  }
  w.put(dlc, 4);
}

}  // namespace

std::uint16_t crc15(const std::uint8_t* bits, std::uint32_t nbits) noexcept {
  std::uint32_t crc = 0;
  for (std::uint32_t i = 0; i < nbits; ++i) {
    const std::uint32_t next = (bits[i] & 1U) ^ ((crc >> 14) & 1U);
    crc = (crc << 1) & 0x7FFFU;
    if (next != 0) crc ^= 0x4599U;
  }
  return static_cast<std::uint16_t>(crc);
}

FrameBits frame_bits(const CanFrame& frame) noexcept {
  const std::uint8_t max_len = frame.fd ? 64 : 8;
  const std::uint8_t req = frame.len > max_len ? max_len : frame.len;
  const std::uint8_t dlc = frame.fd ? fd_len_to_dlc(req) : req;
  const std::uint8_t len = dlc_to_len(dlc, frame.fd);

  BitWriter w;
  std::uint32_t brs_index = 0;
  write_header(w, frame, dlc, brs_index);
  for (std::uint8_t i = 0; i < len; ++i) w.put(i < req ? frame.data[i] : 0U, 8);

  FrameBits out;
  if (!frame.fd) {
    w.put(crc15(w.data(), w.size()), 15);
    const StuffCount s = count_stuff_bits(w.data(), w.size(), w.size(), true);
    out.stuff_bits = s.total;
    out.nominal_bits = w.size() + s.total + kTrailerBits;
    return out;
  }
  const std::uint32_t dynamic_bits = w.size();
  const StuffCount s = count_stuff_bits(w.data(), dynamic_bits, brs_index, false);
  out.stuff_bits = s.total + fd_crc_fixed_stuff(len);
  const std::uint32_t all = dynamic_bits + s.total + fd_crc_field_bits(len) + kTrailerBits;
  if (!frame.brs) {
    out.nominal_bits = all;
    return out;
  }
  out.nominal_bits = brs_index + 1 + s.before_split + kTrailerBits;
  out.data_bits = all - out.nominal_bits;
  return out;
}

FrameBits worst_case_frame_bits(std::uint8_t len_in, bool extended, bool fd, bool brs) noexcept {
  const std::uint8_t max_len = fd ? 64 : 8;
  const std::uint8_t req = len_in > max_len ? max_len : len_in;
  const std::uint8_t len = fd ? dlc_to_len(fd_len_to_dlc(req), true) : req;
  FrameBits out;
  if (!fd) {
    const std::uint32_t stuffed = (extended ? 54U : 34U) + 8U * len;  // SOF .. CRC
    out.stuff_bits = (stuffed - 1) / 4;
    out.nominal_bits = stuffed + out.stuff_bits + kTrailerBits;
    return out;
  }
  const std::uint32_t header = extended ? 41U : 22U;  // SOF .. DLC
  const std::uint32_t dynamic = header + 8U * len;
  const std::uint32_t dyn_stuff = (dynamic - 1) / 4;
  out.stuff_bits = dyn_stuff + fd_crc_fixed_stuff(len);
  const std::uint32_t all = dynamic + dyn_stuff + fd_crc_field_bits(len) + kTrailerBits;
  if (!brs) {
    out.nominal_bits = all;
    return out;
  }
  const std::uint32_t arb = header - 5;  // SOF .. BRS (ESI + DLC follow at the data rate)
  out.nominal_bits = arb + (arb - 1) / 4 + kTrailerBits;
  out.data_bits = all - out.nominal_bits;
  return out;
}

std::int64_t frame_duration_ns(const FrameBits& bits, const BusBitrates& rates) noexcept {
  const std::uint64_t nominal = rates.nominal_bps == 0 ? 1 : rates.nominal_bps;
  const std::uint64_t data = rates.data_bps == 0 ? nominal : rates.data_bps;
  // ns = bits * 1e9 / bps, exact in integers; rounded up per phase.
  const std::uint64_t a = (std::uint64_t{bits.nominal_bits} * 1'000'000'000ULL + nominal - 1) / nominal;
  const std::uint64_t b = (std::uint64_t{bits.data_bits} * 1'000'000'000ULL + data - 1) / data;
  return static_cast<std::int64_t>(a + b);
}

}  // namespace tandem::drivers
