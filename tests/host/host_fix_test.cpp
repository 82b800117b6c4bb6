// host/host_fix: --fix on a temporary copy of a captured tree: only the
// run-time-safe changes are planned and written, and the tree then judges
// as fixed for exactly those items.
#include "host/host_fix.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "tests/host/test_util.hpp"

namespace tandem::host {
namespace {

namespace fs = std::filesystem;
using test::item;

class FixOnACopy : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tandem-host-fix-" + std::to_string(getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::copy(test::data_dir() / "mixed", dir_, fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }
  HostFacts facts() const {
    HostQuery q;
    q.root = dir_;
    q.core = 3;
    q.can_ifaces = {"can0", "can1", "can2"};
    return read_host_facts(q);
  }
  std::string file(const std::string& abs) const {
    std::ifstream in(under_root(dir_, abs));
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  fs::path dir_;
};

TEST_F(FixOnACopy, PlansOnlyTheRunTimeSafeChanges) {
  const auto plan = plan_fixes(facts());
  std::vector<std::string> got;
  for (const FixAction& a : plan) got.push_back(a.item + " " + a.path + " " + a.value);
  const std::vector<std::string> want = {
      "governor /sys/devices/system/cpu/cpu3/cpufreq/scaling_governor performance",
      "governor /sys/devices/system/cpu/cpu7/cpufreq/scaling_governor performance",
      "can_irq.can0 /proc/irq/45/smp_affinity_list 0-2,4-6",
      "can_irq.can1 /proc/irq/61/smp_affinity_list 0-2,4-6",  // IRQ 60 is already on 2
      "thp /sys/kernel/mm/transparent_hugepage/enabled madvise",
  };
  EXPECT_EQ(got, want);  // nothing for swap, RT throttling, limits or the command line
}

TEST_F(FixOnACopy, WritesThemAndTheTreeJudgesFixed) {
  auto plan = plan_fixes(facts());
  apply_fixes(plan, dir_);
  for (const FixAction& a : plan) EXPECT_TRUE(a.applied) << a.path << ": " << a.error;
  EXPECT_EQ(file("/proc/irq/45/smp_affinity_list"), "0-2,4-6\n");
  EXPECT_EQ(file("/sys/devices/system/cpu/cpu7/cpufreq/scaling_governor"), "performance\n");
  const HostFacts after = facts();
  const auto items = judge_host(after, {3, 1000, 80});
  EXPECT_EQ(item(items, "governor").verdict, Verdict::kOk);
  EXPECT_EQ(item(items, "can_irq.can0").verdict, Verdict::kOk);
  EXPECT_EQ(item(items, "can_irq.can1").verdict, Verdict::kOk);
  EXPECT_EQ(item(items, "thp").verdict, Verdict::kOk);
  // Left alone on purpose (docs/host-check.md).
  EXPECT_EQ(item(items, "swap").verdict, Verdict::kWarn);
  EXPECT_EQ(item(items, "rt_throttling").verdict, Verdict::kWarn);
  EXPECT_EQ(item(items, "memlock").verdict, Verdict::kWarn);
  EXPECT_EQ(item(items, "smt").verdict, Verdict::kWarn);  // a kernel command line matter
  EXPECT_TRUE(plan_fixes(after).empty());                 // a second --fix has nothing to do
}

TEST_F(FixOnACopy, AFailedWriteIsReportedAndTheRestStillApplied) {
  std::vector<FixAction> plan = {{"thp", "/no/such/dir/enabled", "madvise", false, ""},
                                 {"thp", "/sys/kernel/mm/transparent_hugepage/enabled", "never", false, ""}};
  apply_fixes(plan, dir_);
  EXPECT_FALSE(plan[0].applied);
  EXPECT_FALSE(plan[0].error.empty());
  EXPECT_TRUE(plan[1].applied);
  EXPECT_EQ(file("/sys/kernel/mm/transparent_hugepage/enabled"), "never\n");
}

TEST(Fix, NothingToDoOnTheRealTimeHost) {
  EXPECT_TRUE(plan_fixes(test::facts_of("rt-host", 2, {"can0"})).empty());
}

}  // namespace
}  // namespace tandem::host
