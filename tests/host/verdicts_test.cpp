// host/verdicts: every item on the three captured trees, and the rules the
// trees do not reach on facts changed one field at a time.
#include "host/verdicts.hpp"

#include <gtest/gtest.h>

#include "tests/host/test_util.hpp"

namespace tandem::host {
namespace {

using test::facts_of;
using test::item;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Verdicts, RealTimeHostIsAllOk) {
  const HostFacts f = facts_of("rt-host", 2, {"can0"});
  const auto items = judge_host(f, {2, 1000, 80});
  for (const Item& i : items) EXPECT_EQ(i.verdict, Verdict::kOk) << i.id << ": " << i.finding;
  EXPECT_EQ(items.size(), 12U);
  EXPECT_TRUE(has(item(items, "kernel").finding, "/sys/kernel/realtime = 1"));
  EXPECT_TRUE(has(item(items, "smt").finding, "sibling 6 isolated too"));
  EXPECT_TRUE(has(item(items, "can_irq.can0").finding, "IRQ 130 on 3"));
  EXPECT_TRUE(has(item(items, "rt_throttling").finding, "off"));
  EXPECT_TRUE(has(item(items, "memlock").finding, "tandem-rt@.service"));
  EXPECT_EQ(kernel_cmdline_to_add(f), "");
  EXPECT_EQ(housekeeping_cpus(f), (CpuSet{0, 1, 3, 4, 5, 7}));
}

TEST(Verdicts, StockVm) {
  const HostFacts f = facts_of("stock-vm", 1, {"can0"});
  const auto items = judge_host(f, {1, 1000, 80});
  EXPECT_EQ(item(items, "kernel").verdict, Verdict::kFail);
  EXPECT_TRUE(has(item(items, "kernel").fix, "linux-image-rt-amd64"));
  EXPECT_TRUE(has(item(items, "kernel").finding, "not PREEMPT_RT: 6.18.44-fc-v3296 #1 SMP PREEMPT_DYNAMIC"))
      << item(items, "kernel").finding;
  EXPECT_EQ(item(items, "isolcpus").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "isolcpus").fix, "isolcpus=1"));
  EXPECT_EQ(item(items, "nohz_full").verdict, Verdict::kWarn);
  EXPECT_EQ(item(items, "rcu_nocbs").verdict, Verdict::kWarn);
  EXPECT_EQ(item(items, "governor").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "governor").finding, "no cpufreq"));
  EXPECT_EQ(item(items, "smt").verdict, Verdict::kOk);
  EXPECT_EQ(item(items, "can_irq.can0").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "can_irq.can0").finding, "no interface can0"));
  EXPECT_EQ(item(items, "thp").verdict, Verdict::kOk);  // [madvise]
  EXPECT_EQ(item(items, "swap").verdict, Verdict::kOk);
  EXPECT_EQ(item(items, "rt_throttling").verdict, Verdict::kOk);  // 950000: left on, and why
  EXPECT_EQ(item(items, "memlock").verdict, Verdict::kWarn);      // no user tandem yet
  EXPECT_EQ(item(items, "rtprio").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "rtprio").fix, "LimitRTPRIO=80"));
  EXPECT_EQ(count(items, Verdict::kFail), 1);
  EXPECT_EQ(kernel_cmdline_to_add(f), "isolcpus=1 nohz_full=1 rcu_nocbs=1");
}

TEST(Verdicts, MixedHost) {
  const HostFacts f = facts_of("mixed", 3, {"can0", "can1", "can2"});
  const auto items = judge_host(f, {3, 1000, 80});
  EXPECT_EQ(item(items, "kernel").verdict, Verdict::kOk);  // from the version string alone
  EXPECT_TRUE(has(item(items, "kernel").finding, "/sys/kernel/realtime missing"));
  EXPECT_EQ(item(items, "isolcpus").verdict, Verdict::kOk);
  EXPECT_EQ(item(items, "nohz_full").verdict, Verdict::kWarn);  // on the command line, but sysfs says (null)
  EXPECT_EQ(item(items, "rcu_nocbs").verdict, Verdict::kOk);
  EXPECT_EQ(item(items, "governor").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "governor").fix, "echo performance > /sys/devices/system/cpu/cpu7/cpufreq/"));
  EXPECT_EQ(item(items, "smt").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "smt").finding, "sibling 7"));
  const Item& can0 = item(items, "can_irq.can0");
  EXPECT_EQ(can0.verdict, Verdict::kWarn);
  EXPECT_TRUE(has(can0.fix, "echo 0-2,4-6 > /proc/irq/45/smp_affinity_list")) << can0.fix;
  EXPECT_TRUE(has(can0.fix, "IRQBALANCE_BANNED_CPULIST=3,7"));
  const Item& can1 = item(items, "can_irq.can1");
  EXPECT_EQ(can1.verdict, Verdict::kWarn);
  EXPECT_TRUE(has(can1.finding, "IRQ 61 on 3")) << can1.finding;
  EXPECT_TRUE(has(can1.finding, "IRQ 60 on 2"));
  EXPECT_FALSE(has(can1.fix, "/proc/irq/60/"));  // already off the control CPUs
  EXPECT_EQ(item(items, "can_irq.can2").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "can_irq.can2").finding, "USB"));
  EXPECT_EQ(item(items, "thp").verdict, Verdict::kWarn);
  EXPECT_EQ(item(items, "swap").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "swap").finding, "/dev/sda3"));
  EXPECT_EQ(item(items, "rt_throttling").verdict, Verdict::kWarn);  // 50 %
  EXPECT_EQ(item(items, "memlock").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "memlock").finding, "8192 KiB"));
  // 95 from @realtime, lowered to the user's hard limit of 10 (pam_limits does the same).
  EXPECT_EQ(item(items, "rtprio").verdict, Verdict::kWarn);
  EXPECT_TRUE(has(item(items, "rtprio").finding, "lowered to the hard limit"))
      << item(items, "rtprio").finding;
  EXPECT_EQ(count(items, Verdict::kFail), 0);  // warnings only
  // The flags of isolcpus= stay; the sibling joins every list.
  EXPECT_EQ(kernel_cmdline_to_add(f), "isolcpus=nohz,domain,3,7 nohz_full=3,7 rcu_nocbs=3,7");
}

TEST(Verdicts, RtprioBelowThePriorityIsRefusedByTheUnit) {
  HostFacts f = facts_of("rt-host", 2);
  f.unit = unit_limits_from("LimitMEMLOCK=64M\n", "/lib/systemd/system/tandem-rt@.service");
  const auto items = judge_host(f, {2, 1000, 80});
  EXPECT_EQ(item(items, "memlock").verdict, Verdict::kFail);  // mlockall needs unlimited
  EXPECT_EQ(item(items, "rtprio").verdict, Verdict::kFail);   // not set: systemd's default is 0
  EXPECT_TRUE(has(item(items, "rtprio").fix, "LimitRTPRIO=80 in [Service]"));
  f.unit = unit_limits_from("LimitMEMLOCK=infinity\nLimitRTPRIO=80\n", "u");
  EXPECT_EQ(item(judge_host(f, {2, 1000, 80}), "rtprio").verdict, Verdict::kOk);
  EXPECT_EQ(item(judge_host(f, {2, 1000, 81}), "rtprio").verdict, Verdict::kFail);
}

TEST(Verdicts, TheProcessesOwnLimitsWinWhenMeasured) {
  HostFacts f = facts_of("rt-host", 2);
  f.process.measured = true;
  f.process.memlock_bytes = {LimitSetting::Kind::kValue, 8U << 20, "getrlimit"};
  f.process.rtprio = {LimitSetting::Kind::kUnlimited, 0, "getrlimit"};
  const auto items = judge_host(f, {2, 1000, 80});
  EXPECT_EQ(item(items, "memlock").verdict, Verdict::kFail);  // the unit would be fine, this shell is not
  EXPECT_TRUE(has(item(items, "memlock").finding, "getrlimit"));
  EXPECT_EQ(item(items, "rtprio").verdict, Verdict::kOk);
}

TEST(Verdicts, RtThrottlingRules) {
  HostFacts f = facts_of("rt-host", 2);
  f.rt_runtime_us = "0";
  EXPECT_EQ(item(judge_host(f, {}), "rt_throttling").verdict, Verdict::kFail);
  f.rt_runtime_us = "950000";
  EXPECT_EQ(item(judge_host(f, {}), "rt_throttling").verdict, Verdict::kOk);
  f.rt_runtime_us = "899999";
  EXPECT_EQ(item(judge_host(f, {}), "rt_throttling").verdict, Verdict::kWarn);
  f.rt_runtime_us = "lots";
  EXPECT_EQ(item(judge_host(f, {}), "rt_throttling").verdict, Verdict::kWarn);
}

TEST(Verdicts, KernelRules) {
  HostFacts f = facts_of("stock-vm", 1);
  f.uname_version = "#1 SMP PREEMPT_RT Debian 6.1.115-1";
  EXPECT_EQ(item(judge_host(f, {1}), "kernel").verdict, Verdict::kOk);
  f.uname_version.reset();
  f.sys_realtime = "0";
  EXPECT_EQ(item(judge_host(f, {1}), "kernel").verdict, Verdict::kFail);
}

TEST(Verdicts, NohzFullOnTheCommandLineOfAKernelWithoutIt) {
  HostFacts f = facts_of("stock-vm", 1);
  f.cmdline = "ro nohz_full=1";
  ASSERT_FALSE(f.nohz_full);
  const Item i = item(judge_host(f, {1}), "nohz_full");  // a copy: the vector is a temporary
  EXPECT_EQ(i.verdict, Verdict::kWarn);
  EXPECT_TRUE(has(i.finding, "ignores it"));
}

TEST(Verdicts, RcuNocbsIsImpliedByNohzFull) {
  HostFacts f = facts_of("rt-host", 2);
  f.cmdline = "ro isolcpus=2,6 nohz_full=2,6";
  const Item i = item(judge_host(f, {2}), "rcu_nocbs");
  EXPECT_EQ(i.verdict, Verdict::kOk);
  EXPECT_TRUE(has(i.finding, "implied by nohz_full"));
}

TEST(Verdicts, UnparsableListsAreWarningsNotGuesses) {
  HostFacts f = facts_of("rt-host", 2);
  f.isolated = "2-x";
  const Item i = item(judge_host(f, {2}), "isolcpus");
  EXPECT_EQ(i.verdict, Verdict::kWarn);
  EXPECT_TRUE(has(i.finding, "cannot parse"));
}

TEST(Verdicts, GovernorWithoutPerformanceAsksForTheFirmware) {
  HostFacts f = facts_of("mixed", 3);
  f.governors = {{3, "schedutil", "schedutil powersave"}};
  const Item i = item(judge_host(f, {3}), "governor");
  EXPECT_EQ(i.verdict, Verdict::kWarn);
  EXPECT_TRUE(has(i.fix, "firmware power profile"));
  EXPECT_FALSE(has(i.fix, "echo performance"));
}

TEST(Verdicts, TheAllowedSetCountsNotWhereTheIrqIsNow) {
  HostFacts f = facts_of("mixed", 3, {"can0"});
  f.can[0].irqs[0].effective_affinity_list = "0";  // on cpu0 now, but 0-7 lets the kernel move it to 3
  const Item i = item(judge_host(f, {3}), "can_irq.can0");
  EXPECT_EQ(i.verdict, Verdict::kWarn);
  EXPECT_TRUE(has(i.finding, "IRQ 45 on 0-7 (now on 0)")) << i.finding;
}

TEST(Verdicts, NoHousekeepingCpuLeftForTheIrq) {
  HostFacts f = facts_of("mixed", 3, {"can0"});
  f.cpus_online = "3,7";
  const Item i = item(judge_host(f, {3}), "can_irq.can0");
  EXPECT_EQ(i.verdict, Verdict::kWarn);
  EXPECT_TRUE(has(i.fix, "no housekeeping CPU"));
}

}  // namespace
}  // namespace tandem::host
