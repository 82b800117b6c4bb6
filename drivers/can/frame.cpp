#include "drivers/can/frame.hpp"

namespace tandem::drivers {
namespace {
constexpr std::array<std::uint8_t, 16> kDlcToLen{0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
}  // namespace

std::uint8_t fd_len_to_dlc(std::uint8_t len) noexcept {
  for (std::uint8_t dlc = 0; dlc < kDlcToLen.size(); ++dlc) {
    if (kDlcToLen[dlc] >= len) return dlc;
  }
  return 15;
}

std::uint8_t dlc_to_len(std::uint8_t dlc, bool fd) noexcept {
  const std::uint8_t code = dlc > 15 ? 15 : dlc;
  if (!fd) return code > 8 ? 8 : code;
  return kDlcToLen[code];
}

}  // namespace tandem::drivers
