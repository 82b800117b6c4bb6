#include "rt/syscall_monitor.hpp"

#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <string>
#include <thread>

namespace tandem::rt {
namespace {

// A thread that attaches the monitor, sleeps (allowed) and makes three
// getpid calls (not allowed): exactly those three are counted, by number.
TEST(SyscallMonitor, CountsCallsOutsideTheAllowlist) {
  SyscallMonitor mon;
  mon.start_supervisor();
  std::string why;
  bool attached = false;
  std::uint64_t during = 0, getpid_count = 0;
  std::thread t([&] {
    attached = mon.attach_to_this_thread(SyscallMonitor::rt_allowlist(), why);
    if (!attached) return;
    const std::uint64_t base = mon.total();
    timespec ts{0, 1'000'000};
    for (int i = 0; i < 5; ++i) ::clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
    for (int i = 0; i < 3; ++i) (void)::syscall(SYS_getpid);
    during = mon.total() - base;
    getpid_count = mon.count(SYS_getpid);
  });
  t.join();
  mon.stop();
  ASSERT_TRUE(attached) << why;
  EXPECT_EQ(during, 3u);
  EXPECT_EQ(getpid_count, 3u);
}

// The filter is per thread: other threads' calls are not counted.
TEST(SyscallMonitor, OnlyTheAttachedThreadIsCounted) {
  SyscallMonitor mon;
  mon.start_supervisor();
  std::string why;
  bool attached = false;
  std::thread t([&] { attached = mon.attach_to_this_thread(SyscallMonitor::rt_allowlist(), why); });
  t.join();
  ASSERT_TRUE(attached) << why;
  const std::uint64_t before = mon.total();
  for (int i = 0; i < 10; ++i) (void)::syscall(SYS_getpid);
  EXPECT_EQ(mon.total(), before);
  mon.stop();
}

}  // namespace
}  // namespace tandem::rt
