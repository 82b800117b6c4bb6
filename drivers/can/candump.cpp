#include "drivers/can/candump.hpp"

#include <cstdio>

namespace tandem::drivers {

std::size_t format_candump(const CanFrame& f, const char* iface, char (&out)[kCandumpLineMax]) noexcept {
  constexpr std::uint32_t kErrFlag = 0x20000000U;  // CAN_ERR_FLAG
  const std::int64_t s = f.stamp_ns / 1'000'000'000;
  const std::int64_t us = (f.stamp_ns % 1'000'000'000) / 1000;
  int n = std::snprintf(out, sizeof out, "(%lld.%06lld) %.32s ", static_cast<long long>(s),
                        static_cast<long long>(us < 0 ? -us : us), iface);
  if (f.error) {
    n += std::snprintf(out + n, sizeof out - static_cast<std::size_t>(n), "%08X#",
                       (f.id & 0x1FFFFFFFU) | kErrFlag);
  } else if (f.extended) {
    n += std::snprintf(out + n, sizeof out - static_cast<std::size_t>(n), "%08X#", f.id & 0x1FFFFFFFU);
  } else {
    n += std::snprintf(out + n, sizeof out - static_cast<std::size_t>(n), "%03X#", f.id & 0x7FFU);
  }
  if (f.fd && !f.error) {
    n += std::snprintf(out + n, sizeof out - static_cast<std::size_t>(n), "#%X", f.brs ? 1U : 0U);
  }
  const std::uint8_t len = f.fd ? (f.len > 64 ? 64 : f.len) : (f.len > 8 ? 8 : f.len);
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (std::uint8_t i = 0; i < len && static_cast<std::size_t>(n) + 3 < sizeof out; ++i) {
    out[n++] = kHex[f.data[i] >> 4];
    out[n++] = kHex[f.data[i] & 0x0F];
  }
  out[n] = '\0';
  return static_cast<std::size_t>(n);
}

}  // namespace tandem::drivers
