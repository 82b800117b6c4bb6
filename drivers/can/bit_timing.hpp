#pragma once
// Length of a CAN frame on the wire, bit by bit (ISO 11898-1:2015): the
// simulated bus uses the exact figure computed from the frame content, the
// bus-load proof uses the worst case over all contents. Both count the
// inter-frame space (3 bits), so back-to-back frames add up.
#include <cstdint>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

/// Bits of one frame split by phase. Classical frames and FD frames without
/// BRS are all nominal bits; with BRS the bits from ESI to the end of the CRC
/// field run at the data bitrate.
struct FrameBits {
  std::uint32_t nominal_bits = 0;  ///< at the arbitration (nominal) bitrate, incl. IFS
  std::uint32_t data_bits = 0;     ///< at the data bitrate (FD with BRS only)
  std::uint32_t stuff_bits = 0;    ///< dynamic + fixed stuff bits (already in the two counts)
  [[nodiscard]] constexpr std::uint32_t total() const noexcept { return nominal_bits + data_bits; }
};

struct BusBitrates {
  std::uint32_t nominal_bps = 1'000'000;  ///< arbitration bitrate (classical: the only one)
  std::uint32_t data_bps = 0;             ///< FD data-phase bitrate (0: same as nominal)
};

/// Inter-frame space (intermission) in bits, counted at the end of every frame.
inline constexpr std::uint32_t kIfsBits = 3;

/// Error flag (6) + error delimiter (8) + IFS (3): what a destroyed frame adds
/// after the point where the error was detected.
inline constexpr std::uint32_t kErrorFrameBits = 17;

/// Exact bits of `frame` including its stuff bits (computed from id, DLC,
/// payload and, for classical frames, the CRC-15 value). Payload lengths that
/// are not valid FD lengths are padded to the next valid length with zeros,
/// as SocketCAN does. RT-safe.
[[nodiscard]] FrameBits frame_bits(const CanFrame& frame) noexcept;

/// Upper bound over every payload of the given shape: every possible dynamic
/// stuff bit counted, and with BRS as many of them as possible placed in the
/// slower nominal phase. RT-safe.
[[nodiscard]] FrameBits worst_case_frame_bits(std::uint8_t len, bool extended, bool fd, bool brs) noexcept;

/// Time on the wire in ns, rounded up. RT-safe.
[[nodiscard]] std::int64_t frame_duration_ns(const FrameBits& bits, const BusBitrates& rates) noexcept;

/// CRC-15/CAN (polynomial 0x4599, init 0) over `nbits` bits, MSB first, of
/// `bits` (one bit per byte, 0 or 1). RT-safe.
[[nodiscard]] std::uint16_t crc15(const std::uint8_t* bits, std::uint32_t nbits) noexcept;

}  // namespace tandem::drivers
