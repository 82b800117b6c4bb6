#pragma once
// RT-section guards: per-thread counters of heap allocations and frees (global
// operator new/delete and malloc/calloc/realloc/memalign interposition) and of
// pthread mutex locks (pthread_mutex_lock/trylock/timedlock interposition).
// Link tandem::rt_guard into an executable to install them; the RT thread
// reads its own counters at the start of its RT section and compares.
//
// Under AddressSanitizer/ThreadSanitizer the sanitizer owns malloc: counting
// uses the sanitizer's malloc hooks instead, and under ThreadSanitizer locks
// are not interposed (TSan intercepts them itself), see locks_counted().
#include <cstdint>

namespace tandem::rt {

struct GuardCounts {
  std::uint64_t allocations = 0;  ///< malloc/calloc/realloc/memalign/operator new calls
  std::uint64_t frees = 0;        ///< free/operator delete calls with a non-null pointer
  std::uint64_t locks = 0;        ///< pthread_mutex_lock/trylock/timedlock calls
};

/// Counters of the calling thread since it started. RT-safe.
[[nodiscard]] GuardCounts thread_guard_counts() noexcept;

/// a - b, field by field. RT-safe.
[[nodiscard]] constexpr GuardCounts operator-(const GuardCounts& a, const GuardCounts& b) noexcept {
  return {a.allocations - b.allocations, a.frees - b.frees, a.locks - b.locks};
}

/// False in builds where lock interposition is disabled (TSan).
[[nodiscard]] bool locks_counted() noexcept;

}  // namespace tandem::rt
