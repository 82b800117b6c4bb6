#pragma once
// Operation count of the two-thread stress tests: 10^7 (the figure)
// in every build. Measured on the 2-core VM: ~4 s in release, ~22 s under
// ThreadSanitizer (the threads yield when the ring is full/empty, so a loaded
// machine runs the other side instead of a spin).
#include <cstdint>

namespace tandem::rt::testing {

inline constexpr std::uint64_t kStressOps = 10'000'000;

}  // namespace tandem::rt::testing
