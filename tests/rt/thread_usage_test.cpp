#include "rt/thread_usage.hpp"

#include <gtest/gtest.h>
#include <sys/mman.h>

#include <ctime>

namespace tandem::rt {
namespace {

TEST(ThreadUsage, CountsFirstTouchPageFaults) {
  constexpr std::size_t kPages = 64;
  const std::size_t page = 4096;
  void* p = ::mmap(nullptr, kPages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  const ThreadUsage before = thread_usage();
  auto* bytes = static_cast<volatile unsigned char*>(p);
  for (std::size_t i = 0; i < kPages; ++i) bytes[i * page] = 1;  // one first touch per page
  const ThreadUsage d = thread_usage() - before;
  ::munmap(p, kPages * page);
  // The kernel may map several pages per fault (fault-around, THP), so only
  // "at least one" is a property; none would mean the counter is not read.
  EXPECT_GE(d.minor_faults, 1u);
  EXPECT_EQ(d.major_faults, 0u) << "anonymous memory never needs I/O";
}

TEST(ThreadUsage, ASleepIsAVoluntarySwitch) {
  const ThreadUsage before = thread_usage();
  for (int i = 0; i < 5; ++i) {
    const timespec t{0, 1'000'000};
    ::nanosleep(&t, nullptr);
  }
  EXPECT_GE((thread_usage() - before).voluntary_switches, 5u);
}

}  // namespace
}  // namespace tandem::rt
