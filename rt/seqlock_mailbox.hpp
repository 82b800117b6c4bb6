#pragma once
// Seqlock mailbox for one whole value (a complete gain set) with a version
// number (STYLE.md 8, 20). One writer (non-RT), one or more readers; the RT
// reader never waits: a read that overlaps a write fails and the caller keeps
// what it had, trying again next cycle.
//
// The payload is stored as atomic 64-bit words, so a reader racing a writer is
// not a data race in the C++ memory model (and TSan agrees). Word stores are
// release and word loads acquire (plain moves on x86 and aarch64 ldar/stlr):
// a reader that sees any word of a new write therefore also sees the odd
// sequence number that preceded it, and the re-check of the sequence cannot
// move before the word loads. No standalone fences (TSan does not model them).
// It holds no pointers and may live in shared memory.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace tandem::rt {

enum class ReadResult {
  kOk,      ///< `out` holds a consistent copy of a newer version
  kNoNews,  ///< nothing newer than `have_version`; `out` untouched
  kBusy,    ///< a write was in progress; `out` untouched, retry next cycle
};

template <typename T>
class SeqlockMailbox {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  SeqlockMailbox() = default;
  SeqlockMailbox(const SeqlockMailbox&) = delete;
  SeqlockMailbox& operator=(const SeqlockMailbox&) = delete;

  /// Writer side (single writer). Publishes `value` as version()+1. Never blocks.
  void write(const T& value) noexcept {
    std::uint64_t words[kWords] = {};
    std::memcpy(words, &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: write in progress
    for (std::size_t i = 0; i < kWords; ++i) data_[i].store(words[i], std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Reader side, one attempt. On kOk `out` and `version` hold a consistent
  /// value newer than `have_version`. RT-safe.
  [[nodiscard]] ReadResult try_read(T& out, std::uint64_t& version,
                                    std::uint64_t have_version) const noexcept {
    const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
    if ((s1 & 1U) != 0) return ReadResult::kBusy;
    if (s1 / 2 <= have_version) return ReadResult::kNoNews;
    std::uint64_t words[kWords];
    for (std::size_t i = 0; i < kWords; ++i) words[i] = data_[i].load(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) != s1) return ReadResult::kBusy;
    std::memcpy(&out, words, sizeof(T));
    version = s1 / 2;
    return ReadResult::kOk;
  }

  /// Number of completed writes (0 = never written).
  [[nodiscard]] std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::atomic<std::uint64_t> data_[kWords] = {};
};

}  // namespace tandem::rt
