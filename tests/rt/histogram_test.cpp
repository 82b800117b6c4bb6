#include "rt/histogram.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>

#include "rt/phase_stats.hpp"

namespace tandem::rt {
namespace {

TEST(Histogram, PercentilesAreBinUpperEdgesCappedAtMax) {
  static Histogram h;  // 16 KiB of bins
  h.init(1000);
  for (int i = 0; i < 1000; ++i) h.record(static_cast<std::int64_t>(i) * 100);  // 0 .. 99.9 us
  const Percentiles p = percentiles(h);
  EXPECT_EQ(p.count, 1000u);
  EXPECT_DOUBLE_EQ(p.p50_ns, 50'000.0);   // the 500th value (49.9 us) is in bin [49, 50) us
  EXPECT_DOUBLE_EQ(p.p99_ns, 99'000.0);   // 990th value 98.9 us
  EXPECT_DOUBLE_EQ(p.p999_ns, 99'900.0);  // bin edge 100 us capped at the max 99.9 us
  EXPECT_DOUBLE_EQ(p.max_ns, 99'900.0);
  EXPECT_DOUBLE_EQ(p.mean_ns, 49'950.0);
}

TEST(Histogram, OverflowReportsTheExactMax) {
  static Histogram h;
  h.init(1000);
  h.record(-5);  // clock steps cannot produce negative bins
  h.record(10'000'000);
  EXPECT_EQ(h.bin(0), 1u);
  EXPECT_EQ(h.bin(kHistogramBins - 1), 1u);
  EXPECT_DOUBLE_EQ(quantile_ns(h, 1.0), 10'000'000.0);
  EXPECT_DOUBLE_EQ(quantile_ns(h, 0.5), 1000.0);
}

// The histogram lives in shared memory, writable by other processes of the
// uid (issue 16): a bin width of 0 written there must not raise SIGFPE in
// the control thread's record().
TEST(Histogram, AZeroBinWidthInSharedMemoryIsNotADivisionByZero) {
  static_assert(std::is_standard_layout_v<Histogram>);
  static Histogram h;
  h.init(1000);
  const std::uint32_t zero = 0;
  std::memcpy(reinterpret_cast<unsigned char*>(&h), &zero, sizeof zero);  // another process's write
  ASSERT_EQ(h.bin_width_ns(), 0u);
  h.record(5000);
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(h.bin(kHistogramBins - 1), 1u) << "an unusable width: the overflow bin, max still exact";
  EXPECT_EQ(h.max_ns(), 5000u);
}

TEST(PhaseStats, NamesAndResolutions) {
  static PhaseStats s;
  s.init();
  EXPECT_EQ(s.of(Phase::kWakeup).bin_width_ns(), 1000u);
  EXPECT_EQ(s.of(Phase::kDynamics).bin_width_ns(), 50u);
  s.record(Phase::kControl, 120);
  EXPECT_EQ(s.of(Phase::kControl).bin(2), 1u);
  EXPECT_EQ(phase_name(Phase::kIpc), "ipc");
}

}  // namespace
}  // namespace tandem::rt
