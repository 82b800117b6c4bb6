#pragma once
// Arithmetic on CLOCK_MONOTONIC time points, in integer nanoseconds so that an
// absolute-deadline loop never accumulates rounding error.
#include <cstdint>
#include <ctime>

namespace tandem::rt {

inline constexpr std::int64_t kNsPerS = 1'000'000'000;

/// timespec -> nanoseconds. RT-safe.
[[nodiscard]] constexpr std::int64_t to_ns(const timespec& t) noexcept {
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + static_cast<std::int64_t>(t.tv_nsec);
}

/// nanoseconds -> normalized timespec (0 <= tv_nsec < 1e9, also for negative
/// values). RT-safe.
[[nodiscard]] timespec from_ns(std::int64_t ns) noexcept;

/// t + dt_ns, normalized. RT-safe.
[[nodiscard]] timespec add_ns(const timespec& t, std::int64_t dt_ns) noexcept;

/// a - b in nanoseconds. RT-safe.
[[nodiscard]] constexpr std::int64_t diff_ns(const timespec& a, const timespec& b) noexcept {
  return to_ns(a) - to_ns(b);
}

}  // namespace tandem::rt
