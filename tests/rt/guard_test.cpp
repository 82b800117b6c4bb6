#include "rt/guard.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace tandem::rt {
namespace {

// Keeps the optimizer from removing an allocation whose result is unused.
void* volatile g_sink = nullptr;

TEST(Guard, CatchesADeliberatelyAllocatingSection) {
  const GuardCounts before = thread_guard_counts();
  {
    std::vector<double> v(100);  // operator new
    g_sink = v.data();
    g_sink = std::malloc(16);
    std::free(g_sink);
    auto s = std::make_unique<std::string>(64, 'x');
    g_sink = s.get();
  }
  const GuardCounts d = thread_guard_counts() - before;
  EXPECT_GE(d.allocations, 3u);
  EXPECT_GE(d.frees, 3u);
}

TEST(Guard, CatchesALock) {
  ASSERT_TRUE(locks_counted()) << "not built under ThreadSanitizer, the only build without lock counting";
  std::mutex m;
  const GuardCounts before = thread_guard_counts();
  m.lock();
  m.unlock();
  { std::lock_guard<std::mutex> g(m); }
  EXPECT_EQ((thread_guard_counts() - before).locks, 2u);
}

TEST(Guard, CountsArePerThread) {
  const GuardCounts before = thread_guard_counts();
  std::uint64_t other = 0;
  std::thread t([&] {
    const GuardCounts b = thread_guard_counts();
    for (int i = 0; i < 10; ++i) {
      g_sink = std::malloc(8);
      std::free(g_sink);
    }
    other = (thread_guard_counts() - b).allocations;
  });
  t.join();  // std::thread itself allocates on this thread: count only after the fact
  EXPECT_EQ(other, 10u);
  const GuardCounts mid = thread_guard_counts();
  int sum = 0;
  for (int i = 0; i < 1000; ++i) sum += i;  // an allocation-free section counts 0
  EXPECT_EQ(sum, 499500);
  EXPECT_EQ((thread_guard_counts() - mid).allocations, 0u);
  EXPECT_GE((mid - before).allocations, 1u) << "the std::thread state";
}

}  // namespace
}  // namespace tandem::rt
