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

TEST(PeriodicClock, CountsOverrunsAndRaisesTheFaultAfterTheLimit) {
  PeriodicClock clock(2 * kMs, 3);
  clock.start();
  Tick t = clock.wait();
  EXPECT_FALSE(t.overrun);
  std::int64_t prev_deadline = t.deadline_ns;
  for (int i = 0; i < 3; ++i) {
    busy_for(5 * kMs);  // 2.5 periods of work
    t = clock.wait();
    EXPECT_TRUE(t.overrun);
    EXPECT_GE(t.skipped, 2u);
    EXPECT_EQ((t.deadline_ns - prev_deadline) % (2 * kMs), 0) << "stays on the grid";
    EXPECT_GE(t.wake_ns, t.deadline_ns) << "never woke before its deadline";
    prev_deadline = t.deadline_ns;
    EXPECT_EQ(clock.overrun_fault(), i == 2) << "fault after exactly 3 consecutive overruns";
  }
  EXPECT_EQ(clock.overruns(), 3u);
  EXPECT_GE(clock.skipped_periods(), 6u);
}

TEST(PeriodicClock, OnTimeCyclesResetTheConsecutiveCount) {
  // A generous 20 ms period so machine noise cannot produce an overrun.
  PeriodicClock clock(20 * kMs, 2);
  clock.start();
  (void)clock.wait();
  busy_for(45 * kMs);
  (void)clock.wait();
  EXPECT_EQ(clock.consecutive_overruns(), 1);
  const Tick t = clock.wait();
  EXPECT_FALSE(t.overrun);
  EXPECT_EQ(clock.consecutive_overruns(), 0);
  EXPECT_FALSE(clock.overrun_fault());
  EXPECT_EQ(t.cycle, 2u) << "cycles count wake-ups, not periods";
}

}  // namespace
}  // namespace tandem::rt
