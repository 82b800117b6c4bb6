#pragma once
// One CAN frame (classical or FD) as it crosses the CanBus interface. Layout
// is independent of <linux/can.h> so that the simulated bus and tools work on
// hosts without SocketCAN headers.
#include <array>
#include <cstdint>
#include <type_traits>

namespace tandem::drivers {

struct CanFrame {
  std::uint32_t id = 0;       ///< 11- or 29-bit identifier (no flag bits)
  std::uint8_t len = 0;       ///< payload length in bytes (0..8, FD: 0..64)
  bool extended = false;      ///< 29-bit identifier
  bool fd = false;            ///< CAN FD frame
  bool brs = false;           ///< FD bit-rate switch (data phase at the data bitrate)
  bool error = false;         ///< error frame: id = class bits, data = details (linux/can/error.h)
  std::int64_t stamp_ns = 0;  ///< receive (or bus delivery) time, CLOCK_MONOTONIC ns
  std::array<std::uint8_t, 64> data{};
};
static_assert(std::is_trivially_copyable_v<CanFrame>);

/// Valid CAN FD payload lengths are 0..8, 12, 16, 20, 24, 32, 48, 64.
/// Returns the DLC code (0..15) for a payload length, rounding up to the next
/// valid length; lengths above 64 give 15. RT-safe.
[[nodiscard]] std::uint8_t fd_len_to_dlc(std::uint8_t len) noexcept;

/// DLC code (0..15) -> payload length in bytes for FD frames; classical
/// frames with DLC 9..15 carry 8 bytes (ISO 11898-1). RT-safe.
[[nodiscard]] std::uint8_t dlc_to_len(std::uint8_t dlc, bool fd) noexcept;

}  // namespace tandem::drivers
