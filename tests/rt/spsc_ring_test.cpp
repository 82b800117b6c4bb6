#include "rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <thread>

#include "tests/rt/stress_iterations.hpp"

namespace tandem::rt {
namespace {

// 64 bytes: a torn copy (half old, half new) shows as words that disagree.
struct Item {
  std::array<std::uint64_t, 8> w;
};
Item make(std::uint64_t i) {
  Item it{};
  for (std::size_t k = 0; k < it.w.size(); ++k) it.w[k] = i * 8 + k;
  return it;
}

TEST(SpscRing, FullRingDropsAndCounts) {
  SpscRing<Item, 4> ring;
  for (std::uint64_t i = 0; i < 4; ++i) EXPECT_EQ(ring.push(make(i)), PushResult::kOk);
  EXPECT_EQ(ring.push(make(99)), PushResult::kFull);
  EXPECT_EQ(ring.push(make(98)), PushResult::kFull);
  EXPECT_EQ(ring.dropped(), 2u);
  Item out{};
  for (std::uint64_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out.w[0], i * 8) << "FIFO order";
  }
  EXPECT_FALSE(ring.pop(out));
  EXPECT_EQ(ring.push(make(5)), PushResult::kOk) << "space is reusable after pops";
  EXPECT_EQ(ring.size(), 1u);
}

TEST(SpscRing, IndicesOnSeparateCacheLines) {
  // Layout check that does not depend on private names: the object is at
  // least three cache lines plus the slots (head, tail, slots each aligned).
  EXPECT_GE(sizeof(SpscRing<Item, 4>), 3 * kCacheLine + 4 * sizeof(Item) - kCacheLine);
  EXPECT_EQ(alignof(SpscRing<Item, 4>), kCacheLine);
}

TEST(SpscRing, TwoThreadStressNoLossTearOrReorder) {
  static SpscRing<Item, 1024> ring;  // static: 64 KiB
  const std::uint64_t n = testing::kStressOps;
  std::uint64_t fulls = 0;
  std::thread producer([n, &fulls] {
    for (std::uint64_t i = 0; i < n;) {
      if (ring.push(make(i)) == PushResult::kOk) {
        ++i;
      } else {
        ++fulls;
        std::this_thread::yield();  // retry when full: every item must arrive; yield so a loaded
      }                             // 2-core machine runs the consumer instead of this spin
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t bad = 0;
  std::uint64_t first_bad = 0;
  Item out{};
  while (expected < n) {
    if (!ring.pop(out)) {
      std::this_thread::yield();
      continue;
    }
    for (std::size_t k = 0; k < out.w.size(); ++k) {
      if (out.w[k] != expected * 8 + k && bad++ == 0) first_bad = expected;
    }
    ++expected;  // keep draining after a failure, so the producer can finish
  }
  producer.join();
  EXPECT_EQ(bad, 0u) << "torn or reordered item, first at " << first_bad;
  EXPECT_EQ(expected, n);
  EXPECT_FALSE(ring.pop(out)) << "nothing extra";
  EXPECT_EQ(ring.pushed(), n);
  EXPECT_EQ(ring.dropped(), fulls) << "every refused push is counted as a drop";
}

}  // namespace
}  // namespace tandem::rt
