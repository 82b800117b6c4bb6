// host/host_facts: the parsers on hand-made strings, and read_host_facts()
// on the captured trees of data/ (README.md there says where each came from).
#include "host/host_facts.hpp"

#include <gtest/gtest.h>

#include "error/error.hpp"
#include "tests/host/test_util.hpp"

namespace tandem::host {
namespace {

using test::facts_of;

TEST(CpuList, ParsesTheKernelsForms) {
  EXPECT_EQ(parse_cpu_list("2", 8), (CpuSet{2}));
  EXPECT_EQ(parse_cpu_list("0-3", 8), (CpuSet{0, 1, 2, 3}));
  EXPECT_EQ(parse_cpu_list("5,1,3-4", 8), (CpuSet{1, 3, 4, 5}));
  EXPECT_EQ(parse_cpu_list("managed_irq,domain,2,6", 8), (CpuSet{2, 6}));
  EXPECT_EQ(parse_cpu_list("all", 4), (CpuSet{0, 1, 2, 3}));
  // sysfs nohz_full of a kernel with NO_HZ_FULL but no nohz_full= says "(null)".
  EXPECT_EQ(parse_cpu_list("(null)", 4), CpuSet{});
  EXPECT_EQ(parse_cpu_list("", 4), CpuSet{});
  EXPECT_EQ(parse_cpu_list("2,2,2", 4), CpuSet{2});
}

TEST(CpuList, RefusesWhatItCannotRead) {
  EXPECT_FALSE(parse_cpu_list("x", 4));
  EXPECT_FALSE(parse_cpu_list("3-1", 4));
  EXPECT_FALSE(parse_cpu_list("-1", 4));
  EXPECT_FALSE(parse_cpu_list("0-7:2/4", 8));  // group syntax: not judged rather than misread
}

TEST(CpuList, FormatsTheShortestList) {
  EXPECT_EQ(format_cpu_list({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
  EXPECT_EQ(format_cpu_list({3}), "3");
  EXPECT_EQ(format_cpu_list({}), "");
  EXPECT_EQ(set_difference({0, 1, 2, 3}, {1, 3}), (CpuSet{0, 2}));
  EXPECT_EQ(set_union({1}, {0, 3}), (CpuSet{0, 1, 3}));
}

TEST(Cmdline, LastValueWinsAndInitArgumentsAreIgnored) {
  const std::string c = "ro quiet isolcpus=1 isolcpusx=9 isolcpus=2,3 nosmt -- isolcpus=7 nohz_full=7";
  EXPECT_EQ(cmdline_param(c, "isolcpus"), "2,3");
  EXPECT_EQ(cmdline_param(c, "nosmt"), "");
  EXPECT_FALSE(cmdline_param(c, "nohz_full"));
  EXPECT_FALSE(cmdline_param(c, "isolcpu"));
}

TEST(Interrupts, FindsTheLinesNamingAnInterfaceAsAWord) {
  const std::string t =
      "           CPU0       CPU1\n"
      "  45:     120331      99812  IO-APIC   16-fasteoi   can0, ehci_hcd:usb1\n"
      "  77:          0          0  IO-APIC   18-fasteoi   can01\n"
      "  78:          0          0  PCI-MSI 1-edge      can0-rx\n"
      " NMI:          2          2   Non-maskable interrupts can0\n";
  const auto lines = irqs_naming(t, "can0");
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0].irq, 45);
  EXPECT_EQ(lines[0].names, "IO-APIC   16-fasteoi   can0, ehci_hcd:usb1");
  EXPECT_EQ(lines[1].irq, 78);
  EXPECT_TRUE(irqs_naming(t, "can1").empty());
}

TEST(PamLimits, UserBeatsGroupBeatsStarAndLaterLinesWinAmongEquals) {
  const std::vector<LimitsFile> files = {
      {"limits.conf", "* - memlock 64\n* - rtprio 1\n@rt - rtprio 50\n"},
      {"limits.d/a.conf",
       "@rt - rtprio 60   # later group line\n"
       "tandem hard memlock 1  # hard only: caps the soft limit\n"},
      {"limits.d/b.conf", "*  -  rtprio 99\ntandem soft memlock unlimited\n"}};
  const PamLimits l = pam_limits_for(files, "tandem", {"tandem", "rt"});
  EXPECT_EQ(l.rtprio.kind, LimitSetting::Kind::kValue);
  EXPECT_EQ(l.rtprio.value, 60U);  // the group's later line; "*" 99 does not beat a group
  EXPECT_EQ(l.rtprio.source, "limits.d/a.conf:1");
  // soft unlimited (b.conf:2), but the user's hard line of a.conf caps it at 1 KiB.
  EXPECT_EQ(l.memlock_kib.kind, LimitSetting::Kind::kValue);
  EXPECT_EQ(l.memlock_kib.value, 1U);
  EXPECT_EQ(l.memlock_kib.source, "limits.d/b.conf:2, lowered to the hard limit of limits.d/a.conf:2");
  const PamLimits other = pam_limits_for(files, "operator", {});
  EXPECT_EQ(other.rtprio.value, 99U);
  EXPECT_EQ(other.memlock_kib.value, 64U);
  const PamLimits soft_only = pam_limits_for({{"l", "tandem soft rtprio 70\n"}}, "tandem", {});
  EXPECT_EQ(soft_only.rtprio.value, 70U);
}

TEST(UnitLimits, ReadsSystemdValues) {
  const UnitLimits u = unit_limits_from("[Service]\nLimitMEMLOCK=64M\nLimitRTPRIO=50:99\n", "/x.service");
  EXPECT_EQ(u.memlock_bytes.kind, LimitSetting::Kind::kValue);
  EXPECT_EQ(u.memlock_bytes.value, 64U << 20);
  EXPECT_EQ(u.memlock_bytes.source, "/x.service:2");
  EXPECT_EQ(u.rtprio.value, 50U);  // the soft part
  EXPECT_EQ(unit_limits_from("LimitMEMLOCK=infinity", "u").memlock_bytes.kind,
            LimitSetting::Kind::kUnlimited);
  EXPECT_EQ(unit_limits_from("", "u").rtprio.kind, LimitSetting::Kind::kUnset);
}

TEST(ReadHostFacts, RealTimeHost) {
  const HostFacts f = facts_of("rt-host", 2, {"can0", "sim:romeo_base"});
  EXPECT_FALSE(f.live);
  EXPECT_EQ(f.sys_realtime, "1");
  EXPECT_EQ(f.isolated, "2,6");
  EXPECT_EQ(smt_siblings(f), CpuSet{6});
  EXPECT_EQ(online_cpus(f).size(), 8U);
  ASSERT_EQ(f.governors.size(), 2U);  // the control core and its sibling
  EXPECT_EQ(f.governors[1].cpu, 6);
  EXPECT_EQ(f.governors[1].governor, "performance");
  ASSERT_EQ(f.can.size(), 2U);
  EXPECT_TRUE(f.can[0].present);
  ASSERT_EQ(f.can[0].irqs.size(), 1U);
  EXPECT_EQ(f.can[0].irqs[0].irq, 130);
  EXPECT_EQ(f.can[0].irqs[0].smp_affinity_list, "3");
  EXPECT_TRUE(f.can[1].simulated);
  EXPECT_TRUE(f.user_exists);
  EXPECT_EQ(f.unit.path, "/lib/systemd/system/tandem-rt@.service");
  EXPECT_EQ(f.unit.memlock_bytes.kind, LimitSetting::Kind::kUnlimited);
  EXPECT_EQ(f.unit.rtprio.value, 99U);
  EXPECT_FALSE(f.process.measured);  // never for a captured tree
}

TEST(ReadHostFacts, StockVmAsCaptured) {
  const HostFacts f = facts_of("stock-vm", 1, {"can0"});
  EXPECT_FALSE(f.sys_realtime);
  ASSERT_TRUE(f.proc_version);
  EXPECT_NE(f.proc_version->find("PREEMPT_DYNAMIC"), std::string::npos);
  EXPECT_EQ(f.isolated, "");
  EXPECT_FALSE(f.nohz_full);  // this kernel has no NO_HZ_FULL
  ASSERT_EQ(f.governors.size(), 1U);
  EXPECT_FALSE(f.governors[0].governor);  // no cpufreq in the VM
  EXPECT_FALSE(f.can[0].present);
  EXPECT_TRUE(f.can[0].irqs.empty());
  EXPECT_FALSE(f.user_exists);
  EXPECT_FALSE(f.unit.path);
  EXPECT_EQ(f.rt_runtime_us, "950000");
}

TEST(ReadHostFacts, MixedHostFindsIrqsBySysfsAndLimitsByPrecedence) {
  const HostFacts f = facts_of("mixed", 3, {"can0", "can1", "can2"});
  ASSERT_EQ(f.can.size(), 3U);
  ASSERT_EQ(f.can[0].irqs.size(), 1U);  // "can0, ehci_hcd:usb1", not "can01"
  EXPECT_EQ(f.can[0].irqs[0].irq, 45);
  ASSERT_EQ(f.can[1].irqs.size(), 2U);  // the driver names its IRQs peak_pciefd: found by msi_irqs
  EXPECT_EQ(f.can[1].irqs[0].source, "sysfs device/msi_irqs");
  EXPECT_TRUE(f.can[2].present);
  EXPECT_TRUE(f.can[2].irqs.empty());
  EXPECT_EQ(f.pam.memlock_kib.value, 8192U);
  EXPECT_EQ(f.pam.memlock_kib.source, "/etc/security/limits.d/95-tandem.conf:1");
  // The group's soft 95 (the user's line is "hard" only), lowered to the user's hard 10.
  EXPECT_EQ(f.pam.rtprio.value, 10U);
  EXPECT_EQ(f.pam.rtprio.source,
            "/etc/security/limits.d/90-realtime.conf:1, lowered to the hard limit of "
            "/etc/security/limits.d/95-tandem.conf:2");
}

TEST(ReadHostFacts, RefusesABadRoot) {
  HostQuery q;
  q.root = test::data_dir() / "no-such-tree";
  try {
    (void)read_host_facts(q);
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos);
  }
}

}  // namespace
}  // namespace tandem::host
