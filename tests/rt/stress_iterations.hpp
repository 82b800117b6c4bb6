#pragma once
// Operation counts of the two-thread stress tests. 10^7 by default (the
// issue's figure). Under ThreadSanitizer every atomic access goes through the
// runtime (~20-50x slower on this 2-core VM), so the count is scaled to 1e6
// there to keep the test near the ~60 s budget; TSan's job in that build is
// to see the interleavings, which a shorter run on 2 cores still covers.
#include <cstdint>

namespace tandem::rt::testing {

#if defined(__SANITIZE_THREAD__)
inline constexpr std::uint64_t kStressOps = 1'000'000;
#else
inline constexpr std::uint64_t kStressOps = 10'000'000;
#endif

}  // namespace tandem::rt::testing
