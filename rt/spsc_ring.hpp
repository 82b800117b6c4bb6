#pragma once
// Lock-free single-producer single-consumer ring of trivially copyable items
// (STYLE.md 8). Fixed power-of-two capacity, so the object has one size and
// can live in shared memory (it holds no pointers). The producer never
// blocks: a full ring drops the item and counts it.
//
// Indices are free-running 64-bit counters, each on its own cache line, so
// the two sides never write the same line; every slot is written before its
// index is published with release and read after an acquire.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace tandem::rt {

inline constexpr std::size_t kCacheLine = 64;
/// The page size the shared-memory layouts are aligned to (x86-64 and the
/// arm64 Debian kernel): what ShmRegion::make_read_only_except protects by.
inline constexpr std::size_t kPageSize = 4096;

enum class PushResult { kOk, kFull };

/// `ConsumerAlign` = kPageSize puts the consumer's index alone on its own
/// page, so a consumer in another process can map everything else of the
/// ring read-only (ShmRegion::make_read_only_except).
template <typename T, std::size_t Capacity, std::size_t ConsumerAlign = kCacheLine>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "ring items are copied as bytes and may live in shm");
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::atomic<std::uint64_t>::is_always_lock_free);
  static_assert(ConsumerAlign >= kCacheLine && (ConsumerAlign & (ConsumerAlign - 1)) == 0);

 public:
  static constexpr std::size_t kCapacity = Capacity;

  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer side. Copies `item` in, or drops it if the ring is full. RT-safe.
  [[nodiscard]] PushResult push(const T& item) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= Capacity) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return PushResult::kFull;
    }
    slots_[head & (Capacity - 1)] = item;
    head_.store(head + 1, std::memory_order_release);
    return PushResult::kOk;
  }

  /// Consumer side. Copies the oldest item out; false if empty. Never blocks.
  [[nodiscard]] bool pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Items pushed so far (either side; approximate while running).
  [[nodiscard]] std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }
  /// Items dropped because the ring was full.
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  /// Items waiting (either side; approximate while running).
  /// The one word the consumer writes (its index), alone on its
  /// ConsumerAlign-aligned block.
  [[nodiscard]] const void* consumer_index() const noexcept { return &tail_; }
  [[nodiscard]] std::size_t size() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                    tail_.load(std::memory_order_acquire));
  }

 private:
  alignas(kCacheLine) std::atomic<std::uint64_t> head_{0};     // written by the producer only
  std::atomic<std::uint64_t> dropped_{0};                      // written by the producer only
  alignas(ConsumerAlign) std::atomic<std::uint64_t> tail_{0};  // written by the consumer only
  alignas(ConsumerAlign) T slots_[Capacity];
};

}  // namespace tandem::rt
