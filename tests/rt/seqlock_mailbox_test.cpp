#include "rt/seqlock_mailbox.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "tests/rt/stress_iterations.hpp"

namespace tandem::rt {
namespace {

// 21 words (odd size in words and bytes + 4 to exercise padding): every
// field of write v holds v, so a torn read shows mixed values.
struct Gains {
  std::array<double, 20> g;
  std::uint32_t tag;
};
Gains make(std::uint64_t v) {
  Gains x{};
  for (auto& e : x.g) e = static_cast<double>(v);
  x.tag = static_cast<std::uint32_t>(v);
  return x;
}

TEST(SeqlockMailbox, VersionsAndNoNews) {
  SeqlockMailbox<Gains> box;
  Gains out = make(7);
  std::uint64_t version = 0;
  EXPECT_EQ(box.try_read(out, version, 0), ReadResult::kNoNews) << "never written";
  EXPECT_EQ(out.tag, 7u) << "untouched";
  box.write(make(1));
  box.write(make(2));
  EXPECT_EQ(box.version(), 2u);
  ASSERT_EQ(box.try_read(out, version, 0), ReadResult::kOk);
  EXPECT_EQ(version, 2u);
  EXPECT_EQ(out.tag, 2u);
  EXPECT_EQ(box.try_read(out, version, 2), ReadResult::kNoNews);
}

TEST(SeqlockMailbox, TwoThreadStressNoTornOrStaleRead) {
  static SeqlockMailbox<Gains> box;
  const std::uint64_t writes = testing::kStressOps / 2;  // half the operations are writes, half reads
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t v = 1; v <= writes; ++v) box.write(make(v));
    done.store(true);
  });
  std::uint64_t have = 0, ok = 0, busy = 0, torn = 0, backwards = 0, reads = 0;
  Gains out{};
  while (!done.load() || have < writes) {
    std::uint64_t version = 0;
    const ReadResult r = box.try_read(out, version, have);
    ++reads;
    if (r == ReadResult::kBusy) {
      ++busy;
      continue;
    }
    if (r != ReadResult::kOk) continue;
    ++ok;
    if (version <= have) ++backwards;
    // Single writer: write number v is version v and carries value v.
    if (out.tag != static_cast<std::uint32_t>(version)) ++torn;
    for (double e : out.g) {
      if (e != static_cast<double>(version)) ++torn;
    }
    have = version;
    if (torn != 0) break;
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_EQ(have, writes) << "the last version is always seen";
  EXPECT_GT(ok, 1u);
  RecordProperty("reads", std::to_string(reads));
  RecordProperty("busy", std::to_string(busy));
}

}  // namespace
}  // namespace tandem::rt
