#include "rt/timespec.hpp"

#include <gtest/gtest.h>

namespace tandem::rt {
namespace {

TEST(Timespec, AddCarriesIntoSeconds) {
  const timespec t{10, 999'999'000};
  const timespec u = add_ns(t, 2'000);
  EXPECT_EQ(u.tv_sec, 11);
  EXPECT_EQ(u.tv_nsec, 1'000);
}

TEST(Timespec, NegativeValuesNormalizeToFloor) {
  const timespec t = from_ns(-1);
  EXPECT_EQ(t.tv_sec, -1);
  EXPECT_EQ(t.tv_nsec, 999'999'999);
  EXPECT_EQ(to_ns(t), -1);
}

TEST(Timespec, MillionPeriodsDoNotDrift) {
  timespec t{0, 0};
  for (int i = 0; i < 1'000'000; ++i) t = add_ns(t, 1'000'000);
  EXPECT_EQ(t.tv_sec, 1000);
  EXPECT_EQ(t.tv_nsec, 0);
  EXPECT_EQ(diff_ns(t, timespec{999, 500'000'000}), 500'000'000);
}

}  // namespace
}  // namespace tandem::rt
