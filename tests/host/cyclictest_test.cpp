// host/cyclictest: the --json parser on a captured run (this VM, 2 s,
// SCHED_FIFO 90 on core 1: data/cyclictest/stock-vm-2s.json) and on small
// hand-made files for the cases that run does not have; judge_latency on each.
#include "host/cyclictest.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "error/error.hpp"
#include "host/verdicts.hpp"
#include "tests/host/test_util.hpp"

namespace tandem::host {
namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A cyclictest --json file of one thread with the given histogram.
std::string json_of(const std::string& histogram, int cycles, int max_us, const std::string& cmd) {
  return R"({"cmdline:": ")" + cmd + R"(", "sysinfo": {"realtime": 1}, "thread": {"0": {"histogram": {)" +
         histogram + R"(}, "cycles": )" + std::to_string(cycles) + R"(, "min": 3, "max": )" +
         std::to_string(max_us) + R"(, "cpu": 2}}})";
}
const std::string kFifo5s = "cyclictest -q -m -p 90 -t 1 -a 2 -i 1000 -D 5s -h 20000 --json=x";

TEST(CyclictestParse, CapturedRun) {
  const CyclictestResult r =
      parse_cyclictest_json(read(test::data_dir() / "cyclictest/stock-vm-2s.json"), 1000, 0);
  ASSERT_TRUE(r.ran);
  // Figures of the file, recomputed by hand from its histogram (1992 wake-ups, all within 20 ms).
  EXPECT_EQ(r.wakeups, 1992U);
  EXPECT_EQ(r.overflows, 0U);
  EXPECT_DOUBLE_EQ(r.seconds, 2.0);  // from its -D 2s
  EXPECT_EQ(r.expected_wakeups, 2000U);
  EXPECT_EQ(r.lost_wakeups, 8U);
  EXPECT_EQ(r.min_us, 16);
  EXPECT_EQ(r.p50_us, 36);
  EXPECT_EQ(r.p99_us, 78);
  EXPECT_EQ(r.p999_us, 1601);
  EXPECT_EQ(r.max_us, 2327);
  EXPECT_EQ(r.core, 1);
  EXPECT_TRUE(r.fifo);
  EXPECT_FALSE(r.kernel_realtime);
  const Item i = judge_latency(r, {1, 1000, 80});
  EXPECT_EQ(i.verdict, Verdict::kFail);  // 2.3 ms: more than a whole period late
  EXPECT_NE(i.finding.find("p50 36 us, p99 78 us, max 2327 us against a period of 1000 us"),
            std::string::npos)
      << i.finding;
}

TEST(CyclictestParse, OverflowsCountAboveEveryBin) {
  // 100 wake-ups, 95 in the histogram, 5 beyond 20 ms: p99 is among the overflows = the maximum.
  const CyclictestResult r =
      parse_cyclictest_json(json_of(R"("10": 90, "11": 5)", 100, 25000, kFifo5s), 1000, 5);
  EXPECT_EQ(r.overflows, 5U);
  EXPECT_EQ(r.p50_us, 10);
  EXPECT_EQ(r.p99_us, 25000);
  EXPECT_TRUE(r.kernel_realtime);
}

TEST(CyclictestJudge, HalfAPeriodIsTheLine) {
  const auto run = [](int max_us, int cycles, const std::string& cmd) {
    return judge_latency(
        parse_cyclictest_json(json_of(R"("10": )" + std::to_string(cycles), cycles, max_us, cmd), 1000, 5),
        {2, 1000, 80});
  };
  EXPECT_EQ(run(40, 5000, kFifo5s).verdict, Verdict::kOk);
  EXPECT_EQ(run(500, 5000, kFifo5s).verdict, Verdict::kOk);
  EXPECT_EQ(run(501, 5000, kFifo5s).verdict, Verdict::kWarn);
  EXPECT_EQ(run(1000, 5000, kFifo5s).verdict, Verdict::kWarn);
  EXPECT_EQ(run(1001, 5000, kFifo5s).verdict, Verdict::kFail);
  EXPECT_EQ(run(40, 4990, kFifo5s).verdict, Verdict::kWarn);  // 10 of 5000 lost: more than 0.1 %
  EXPECT_EQ(run(40, 4995, kFifo5s).verdict, Verdict::kOk);
  const Item other = run(40, 5000, "cyclictest -q -t 1 -a 2 -i 1000 -D 5s -h 20000");  // no -p: SCHED_OTHER
  EXPECT_EQ(other.verdict, Verdict::kWarn);
  EXPECT_NE(other.fix.find("root"), std::string::npos);
}

TEST(CyclictestJudge, NotRunIsAWarning) {
  CyclictestResult r;
  r.error = "cannot run cyclictest: No such file or directory (package rt-tests: apt install rt-tests)";
  const Item i = judge_latency(r, {});
  EXPECT_EQ(i.verdict, Verdict::kWarn);
  EXPECT_EQ(i.fix, "apt install rt-tests");
}

TEST(CyclictestParse, RefusesWhatIsNotACyclictestFile) {
  for (const std::string bad : {"", "{", R"({"thread": {}})", R"({"thread": {"0": {"max": 3}}})",
                                R"({"thread": {"0": {"max": 3, "histogram": {"x": 1}}}})"}) {
    try {
      (void)parse_cyclictest_json(bad, 1000, 1);
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kIo);
      EXPECT_NE(std::string(e.what()).find("cyclictest output"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace tandem::host
