#include "rt/periodic_clock.hpp"

#include <gtest/gtest.h>

#include <ctime>

namespace tandem::rt {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(NextDeadline, OnTimeIsOnePeriodLater) {
  const NextDeadline d = next_deadline(10 * kMs, 10 * kMs + 300'000, kMs);
  EXPECT_EQ(d.deadline_ns, 11 * kMs);
  EXPECT_EQ(d.skipped, 0u);
}

TEST(NextDeadline, OverrunSkipsMissedPeriodsNeverBursts) {
  // Work ended 2.5 periods after the previous deadline: deadlines +1 and +2
  // are gone; the next is +3, on the original grid.
  const NextDeadline d = next_deadline(10 * kMs, 12 * kMs + 500'000, kMs);
  EXPECT_EQ(d.deadline_ns, 13 * kMs);
  EXPECT_EQ(d.skipped, 2u);
  // Ending exactly on the next deadline counts as an overrun (no slack left).
  const NextDeadline e = next_deadline(10 * kMs, 11 * kMs, kMs);
  EXPECT_EQ(e.deadline_ns, 12 * kMs);
  EXPECT_EQ(e.skipped, 1u);
}

void busy_for(std::int64_t ns) {
  const std::int64_t end = monotonic_ns() + ns;
  while (monotonic_ns() < end) {
  }
}

TEST(OverrunCounter, FaultAfterExactlyLimitConsecutiveOverruns) {
  OverrunCounter c(3);
  c.account(2);
  c.account(1);
  EXPECT_FALSE(c.fault());
  c.account(0);  // an on-time cycle resets the run
  EXPECT_EQ(c.consecutive(), 0);
  c.account(1);
  c.account(1);
  EXPECT_FALSE(c.fault());
  c.account(4);
  EXPECT_TRUE(c.fault());
  EXPECT_EQ(c.overruns(), 5u);
  EXPECT_EQ(c.skipped_periods(), 9u);
  c.account(0);
  EXPECT_FALSE(c.fault()) << "the fault is the application's to latch, the counter only counts";
}

// Real time on a noisy VM: only properties a stall cannot break (a stall can
// add overruns, never remove one).
TEST(PeriodicClock, LongCyclesOverrunSkipAndStayOnTheGrid) {
  PeriodicClock clock(2 * kMs, 3);
  clock.start();
  Tick t = clock.wait();
  std::int64_t prev_deadline = t.deadline_ns;
  for (int i = 0; i < 3; ++i) {
    busy_for(5 * kMs);  // 2.5 periods of work
    t = clock.wait();
    EXPECT_TRUE(t.overrun);
    EXPECT_GE(t.skipped, 2u);
    EXPECT_EQ((t.deadline_ns - prev_deadline) % (2 * kMs), 0) << "stays on the grid";
    EXPECT_GT(t.deadline_ns - prev_deadline, 2 * kMs) << "missed deadlines skipped, not run back to back";
    EXPECT_GE(t.wake_ns, t.deadline_ns) << "never woke before its deadline";
    prev_deadline = t.deadline_ns;
  }
  EXPECT_TRUE(clock.overrun_fault()) << "3 consecutive overruns, limit 3";
  EXPECT_GE(clock.overruns(), 3u);
  EXPECT_GE(clock.skipped_periods(), 6u);
}

TEST(PeriodicClock, AnOnTimeCycleEndsTheRun) {
  PeriodicClock clock(20 * kMs, 2);
  clock.start();
  (void)clock.wait();
  busy_for(45 * kMs);
  (void)clock.wait();
  EXPECT_GE(clock.consecutive_overruns(), 1);
  // The next wait follows immediately: on time unless the VM stalls for
  // 20 ms right here, so allow a few attempts.
  bool on_time = false;
  for (int i = 0; i < 5 && !on_time; ++i) on_time = !clock.wait().overrun;
  EXPECT_TRUE(on_time);
  EXPECT_EQ(clock.consecutive_overruns(), 0);
  EXPECT_FALSE(clock.overrun_fault());
}

// Two clocks started apart on the same offset wake on one grid (a team's
// controllers in phase): every deadline + offset is a multiple of the period.
TEST(PeriodicClock, AlignedStartsShareOneGrid) {
  constexpr std::int64_t kPeriod = 2 * kMs;
  constexpr std::int64_t kOffset = 1'797'846'340'447'123'457;  // CLOCK_REALTIME − CLOCK_MONOTONIC, say
  PeriodicClock a(kPeriod, 100);
  a.start_aligned(kOffset);
  const Tick ta = a.wait();
  busy_for(kMs / 3);  // the second one starts a third of a period later
  PeriodicClock b(kPeriod, 100);
  b.start_aligned(kOffset);
  const Tick tb = b.wait();
  for (const Tick& t : {ta, tb}) {
    EXPECT_EQ((t.deadline_ns + kOffset) % kPeriod, 0) << "on the offset's grid";
    EXPECT_GE(t.wake_ns, t.deadline_ns);
  }
  EXPECT_EQ((tb.deadline_ns - ta.deadline_ns) % kPeriod, 0) << "the same grid";
  // A plain start() is on a grid of its own (now + a period).
  PeriodicClock c(kPeriod, 100);
  c.start();
  const Tick tc = c.wait();
  EXPECT_NE((tc.deadline_ns + kOffset) % kPeriod, 0) << "unaligned (1 in 2e6 by chance)";
}

}  // namespace
}  // namespace tandem::rt
