#pragma once
// Time stamps of the LCM tools: stamp_us fields are CLOCK_REALTIME µs since
// the epoch; intervals use CLOCK_MONOTONIC µs.
#include <chrono>
#include <cstdint>

namespace tandem::side {

[[nodiscard]] inline std::int64_t realtime_us() noexcept {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

[[nodiscard]] inline std::int64_t monotonic_us() noexcept {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace tandem::side
