#include "host/verdicts.hpp"

#include <algorithm>
#include <optional>

namespace tandem::host {
namespace {

std::string cpu_word(int cpu) {
  return "cpu" + std::to_string(cpu);
}

bool covers(const CpuSet& set, const CpuSet& needed) {
  return std::all_of(needed.begin(), needed.end(), [&](int c) { return contains(set, c); });
}

// The CPUs a sysfs file names, or the command line's parameter when the
// file is missing (an older kernel); `source` says which was used.
struct Coverage {
  std::optional<CpuSet> cpus;  ///< nullopt: unparsable
  std::string source;
};

Coverage coverage(const std::optional<std::string>& sysfs, const char* sysfs_path, const HostFacts& f,
                  const char* param) {
  const int n = static_cast<int>(online_cpus(f).size());
  if (sysfs) return {parse_cpu_list(*sysfs, n), std::string(sysfs_path) + " = \"" + *sysfs + "\""};
  const auto v = f.cmdline ? cmdline_param(*f.cmdline, param) : std::nullopt;
  if (v) return {parse_cpu_list(*v, n), std::string("/proc/cmdline ") + param + "=" + *v};
  return {CpuSet{}, std::string("no ") + param + "= on /proc/cmdline"};
}

Coverage isolcpus_coverage(const HostFacts& f) {
  return coverage(f.isolated, "/sys/devices/system/cpu/isolated", f, "isolcpus");
}
Coverage nohz_coverage(const HostFacts& f) {
  return coverage(f.nohz_full, "/sys/devices/system/cpu/nohz_full", f, "nohz_full");
}
// rcu_nocbs has no sysfs file; nohz_full CPUs are offloaded too (the kernel
// adds them to the no-callback mask), so either covers a CPU.
CpuSet rcu_nocbs_cpus(const HostFacts& f) {
  CpuSet out;
  const int n = static_cast<int>(online_cpus(f).size());
  if (const auto v = f.cmdline ? cmdline_param(*f.cmdline, "rcu_nocbs") : std::nullopt) {
    if (auto s = parse_cpu_list(*v, n)) out = *s;
  }
  return out;
}

std::string bracketed(const std::string& text) {
  const std::size_t a = text.find('['), b = text.find(']');
  if (a == std::string::npos || b == std::string::npos || b < a) return text;
  return text.substr(a + 1, b - a - 1);
}

const char* kGrub = " (GRUB_CMDLINE_LINUX in /etc/default/grub, then update-grub and reboot)";

Item judge_kernel(const HostFacts& f) {
  Item it{"kernel", Verdict::kOk, "", ""};
  // "Linux version 6.1.0-27-rt-amd64 (builder) (compilers) #1 SMP PREEMPT_RT ...": the release and the
  // #-part.
  std::string version = f.uname_version.value_or("unknown");
  if (f.proc_version) {
    const std::string& pv = *f.proc_version;
    const std::string prefix = "Linux version ";
    const std::size_t rel_end = pv.find(' ', prefix.size());
    const std::size_t hash = pv.find(" #");
    if (pv.starts_with(prefix) && rel_end != std::string::npos && hash != std::string::npos) {
      version = pv.substr(prefix.size(), rel_end - prefix.size()) + " " + pv.substr(hash + 1);
    } else {
      version = pv;
    }
  }
  if (f.sys_realtime && *f.sys_realtime == "1") {
    it.finding = "PREEMPT_RT (/sys/kernel/realtime = 1)";
  } else if (version.find("PREEMPT_RT") != std::string::npos ||
             (f.uname_version && f.uname_version->find("PREEMPT_RT") != std::string::npos)) {
    it.finding = "PREEMPT_RT (kernel version says so; /sys/kernel/realtime missing)";
  } else {
    it.verdict = Verdict::kFail;
    it.finding =
        "not PREEMPT_RT: " + version +
        (f.sys_realtime ? " (/sys/kernel/realtime = " + *f.sys_realtime + ")" : " (no /sys/kernel/realtime)");
    it.fix = "apt install linux-image-rt-amd64 (arm64: linux-image-rt-arm64), then reboot into it";
  }
  return it;
}

Item judge_isolation(const char* id, const Coverage& cov, const HostFacts& f, const std::string& add,
                     const std::string& extra_ok) {
  Item it{id, Verdict::kOk, "", ""};
  const CpuSet need = control_cpus(f);
  if (!cov.cpus) {
    it.verdict = Verdict::kWarn;
    it.finding = "cannot parse " + cov.source;
    it.fix = "kernel command line: " + add + kGrub;
    return it;
  }
  if (contains(*cov.cpus, f.core)) {
    it.finding = cpu_word(f.core) + " covered (" + cov.source + ")";
    return it;
  }
  if (!extra_ok.empty()) {
    it.finding = cpu_word(f.core) + " covered (" + extra_ok + ")";
    return it;
  }
  it.verdict = Verdict::kWarn;
  it.finding = cpu_word(f.core) + " not covered (" + cov.source + ")";
  it.fix = "kernel command line: " + add + kGrub;
  return it;
}

std::string param_to_add(const HostFacts& f, const char* param, const std::optional<CpuSet>& covered) {
  const CpuSet need = control_cpus(f);
  if (covered && covers(*covered, need)) return "";
  const int n = static_cast<int>(online_cpus(f).size());
  CpuSet have;
  std::string flags;
  if (const auto v = f.cmdline ? cmdline_param(*f.cmdline, param) : std::nullopt) {
    if (auto s = parse_cpu_list(*v, n)) have = *s;
    // isolcpus' flags (managed_irq, domain, nohz) stay as they were.
    for (const char* flag : {"nohz", "domain", "managed_irq"}) {
      const std::string w = flag;
      if (*v == w || v->starts_with(w + ",") || v->find("," + w + ",") != std::string::npos) flags += w + ",";
    }
  }
  return std::string(param) + "=" + flags + format_cpu_list(set_union(have, need));
}

Item judge_governor(const HostFacts& f) {
  Item it{"governor", Verdict::kOk, "", ""};
  std::vector<std::string> found, fixes;
  bool missing = false, slow = false;
  for (const auto& g : f.governors) {
    if (!g.governor) {
      missing = true;
      found.push_back(cpu_word(g.cpu) + ": no cpufreq");
      continue;
    }
    found.push_back(cpu_word(g.cpu) + ": " + *g.governor);
    if (*g.governor != "performance") {
      slow = true;
      if (g.available && g.available->find("performance") == std::string::npos) {
        fixes.push_back(cpu_word(g.cpu) + " offers no performance governor (" + *g.available +
                        "): set the firmware power profile to maximum performance");
      } else {
        fixes.push_back("echo performance > /sys/devices/system/cpu/" + cpu_word(g.cpu) +
                        "/cpufreq/scaling_governor");
      }
    }
  }
  for (const auto& s : found) it.finding += (it.finding.empty() ? "" : ", ") + s;
  if (slow) {
    it.verdict = Verdict::kWarn;
    fixes.push_back("at boot: kernel command line cpufreq.default_governor=performance");
  } else if (missing) {
    it.verdict = Verdict::kWarn;
    it.finding += " (no scaling_governor: a VM, or a firmware-controlled frequency; cannot confirm)";
    fixes.push_back("on a vehicle PC: set the firmware (BIOS) power profile to maximum performance");
  }
  for (const auto& s : fixes) it.fix += (it.fix.empty() ? "" : "; ") + s;
  return it;
}

Item judge_smt(const HostFacts& f) {
  Item it{"smt", Verdict::kOk, "", ""};
  if (!f.thread_siblings) {
    it.verdict = Verdict::kWarn;
    it.finding = "no " + cpu_word(f.core) + "/topology/thread_siblings_list: cannot tell";
    return it;
  }
  const CpuSet sib = smt_siblings(f);
  if (sib.empty()) {
    it.finding = "no SMT sibling (thread_siblings_list = " + *f.thread_siblings + ")";
    return it;
  }
  const Coverage iso = isolcpus_coverage(f);
  const CpuSet isolated = iso.cpus.value_or(CpuSet{});
  const CpuSet loose = set_difference(sib, isolated);
  if (loose.empty()) {
    it.finding = "sibling " + format_cpu_list(sib) + " isolated too";
    return it;
  }
  it.verdict = Verdict::kWarn;
  it.finding = "sibling " + format_cpu_list(loose) + " of " + cpu_word(f.core) +
               " is not isolated: whatever runs there shares the control core's execution units and caches";
  it.fix = "kernel command line: isolcpus, nohz_full and rcu_nocbs with " +
           format_cpu_list(set_union({f.core}, sib)) + " (below), or nosmt" + kGrub;
  return it;
}

Item judge_can(const CanFact& c, const HostFacts& f) {
  Item it{"can_irq." + c.iface, Verdict::kOk, "", ""};
  const CpuSet ctrl = control_cpus(f);
  const std::string hk = format_cpu_list(housekeeping_cpus(f));
  if (c.simulated) {
    it.finding = "simulated bus (tandem-sim): no interrupt";
    return it;
  }
  if (c.irqs.empty()) {
    it.verdict = Verdict::kWarn;
    if (!c.present) {
      it.finding = "no interface " + c.iface + " and no IRQ naming it";
      it.fix = "load its driver and bring it up (ip link set " + c.iface +
               " type can bitrate 1000000 dbitrate 5000000 fd on restart-ms 100 && ip link set " + c.iface +
               " up), then run this check again";
    } else {
      it.finding =
          "no IRQ names " + c.iface + " (a USB adapter: its host controller's IRQ carries the frames)";
      it.fix = "find the adapter's controller IRQ N in /proc/interrupts: echo " + hk +
               " > /proc/irq/N/smp_affinity_list";
    }
    return it;
  }
  std::vector<std::string> bad, good;
  for (const IrqFact& q : c.irqs) {
    const std::string name = "IRQ " + std::to_string(q.irq);
    if (!q.smp_affinity_list) {
      bad.push_back(name + ": no /proc/irq/" + std::to_string(q.irq) + "/smp_affinity_list");
      continue;
    }
    const auto aff = parse_cpu_list(*q.smp_affinity_list, static_cast<int>(online_cpus(f).size()));
    const bool on_ctrl = !aff || !set_difference(*aff, set_difference(*aff, ctrl)).empty();
    // The allowed set is what counts: the kernel may move the IRQ anywhere in it.
    std::string where = name + " on " + *q.smp_affinity_list;
    if (q.effective_affinity_list && *q.effective_affinity_list != *q.smp_affinity_list) {
      where += " (now on " + *q.effective_affinity_list + ")";
    }
    (on_ctrl ? bad : good).push_back(where);
    if (on_ctrl && !hk.empty()) {
      it.fix += std::string(it.fix.empty() ? "" : "; ") + "echo " + hk + " > /proc/irq/" +
                std::to_string(q.irq) + "/smp_affinity_list";
    }
  }
  for (const auto& s : good) it.finding += (it.finding.empty() ? "" : ", ") + s;
  if (!bad.empty()) {
    it.verdict = Verdict::kWarn;
    std::string b;
    for (const auto& s : bad) b += (b.empty() ? "" : ", ") + s;
    it.finding = b + " may interrupt the control core" + (good.empty() ? "" : " (" + it.finding + ")");
    if (hk.empty()) {
      it.fix = "no housekeeping CPU is left to move it to (every online CPU is a control CPU)";
    } else {
      it.fix += "; keep irqbalance off it: IRQBALANCE_BANNED_CPULIST=" + format_cpu_list(ctrl) +
                " in /etc/default/irqbalance (or systemctl disable --now irqbalance)";
    }
  } else {
    it.finding += ": off the control CPUs " + format_cpu_list(ctrl);
  }
  return it;
}

Item judge_thp(const HostFacts& f) {
  Item it{"thp", Verdict::kOk, "", ""};
  if (!f.thp_enabled) {
    it.finding = "no transparent hugepages in this kernel";
    return it;
  }
  const std::string mode = bracketed(*f.thp_enabled);
  it.finding = "transparent_hugepage/enabled = " + mode;
  if (mode == "madvise" || mode == "never") return it;
  it.verdict = Verdict::kWarn;
  it.finding += ": khugepaged and fault-time compaction can stall any process, tandem-rt's threads included";
  it.fix =
      "echo madvise > /sys/kernel/mm/transparent_hugepage/enabled; at boot: kernel command line "
      "transparent_hugepage=madvise";
  return it;
}

Item judge_swap(const HostFacts& f) {
  Item it{"swap", Verdict::kOk, "", ""};
  if (!f.swaps) {
    it.finding = "no /proc/swaps (kernel without swap)";
    return it;
  }
  std::vector<std::string> devices;
  std::size_t start = 0;
  bool header = true;
  const std::string& s = *f.swaps;
  while (start <= s.size()) {
    std::size_t end = s.find('\n', start);
    if (end == std::string::npos) end = s.size();
    const std::string line = s.substr(start, end - start);
    if (!header && line.find_first_not_of(" \t") != std::string::npos) {
      devices.push_back(line.substr(0, line.find_first_of(" \t")));
    }
    header = false;
    start = end + 1;
  }
  if (devices.empty()) {
    it.finding = "no swap";
    return it;
  }
  it.verdict = Verdict::kWarn;
  for (const auto& d : devices) it.finding += (it.finding.empty() ? "swap on " : ", ") + d;
  it.finding +=
      ": tandem-rt's memory is locked, but tandem-side, the recorder and the shell can stall on swap-in";
  it.fix = "swapoff -a and remove the swap lines from /etc/fstab (not done by --fix: docs/host-check.md)";
  return it;
}

Item judge_rt_throttling(const HostFacts& f) {
  Item it{"rt_throttling", Verdict::kOk, "", ""};
  if (!f.rt_runtime_us) {
    it.verdict = Verdict::kWarn;
    it.finding = "no /proc/sys/kernel/sched_rt_runtime_us: cannot tell";
    return it;
  }
  const std::string& rt = *f.rt_runtime_us;
  if (rt == "-1") {
    it.finding = "off (sched_rt_runtime_us = -1)";
    return it;
  }
  long long runtime = 0, period = 1'000'000;
  try {
    runtime = std::stoll(rt);
    if (f.rt_period_us) period = std::stoll(*f.rt_period_us);
  } catch (const std::exception&) {
    it.verdict = Verdict::kWarn;
    it.finding = "cannot parse sched_rt_runtime_us = \"" + rt + "\"";
    return it;
  }
  const std::string figures = "sched_rt_runtime_us = " + std::to_string(runtime) +
                              " of sched_rt_period_us = " + std::to_string(period);
  if (runtime <= 0) {
    it.verdict = Verdict::kFail;
    it.finding = figures + ": SCHED_FIFO threads get no CPU time";
    it.fix = "sysctl -w kernel.sched_rt_runtime_us=950000";
  } else if (runtime * 10 < period * 9) {
    it.verdict = Verdict::kWarn;
    it.finding = figures + ": a control thread busier than " + std::to_string(runtime * 100 / period) +
                 " % of its core is stopped for the rest of the period";
    it.fix = "sysctl -w kernel.sched_rt_runtime_us=950000";
  } else {
    it.finding = "on, " + figures + ": a guard against a runaway FIFO thread that a loop using under " +
                 std::to_string(runtime * 100 / period) + " % of its core never meets (left as it is)";
  }
  return it;
}

// memlock and rtprio: what the process gets, from the most direct source there is.
Item judge_limit(const char* id, const HostFacts& f, bool memlock, int priority) {
  Item it{id, Verdict::kOk, "", ""};
  const auto enough = [&](const LimitSetting& s) {
    if (memlock) return s.kind == LimitSetting::Kind::kUnlimited;
    return s.kind == LimitSetting::Kind::kUnlimited ||
           (s.kind == LimitSetting::Kind::kValue && s.value >= static_cast<std::uint64_t>(priority));
  };
  const auto show = [&](const LimitSetting& s, const char* unit) {
    if (s.kind == LimitSetting::Kind::kUnset) return std::string("not set");
    if (s.kind == LimitSetting::Kind::kUnlimited) return std::string("unlimited (") + s.source + ")";
    return std::to_string(s.value) + unit + " (" + s.source + ")";
  };
  const std::string want = memlock ? "unlimited" : ">= " + std::to_string(priority);
  const char* unit_key = memlock ? "LimitMEMLOCK=infinity" : "LimitRTPRIO=";
  const std::string unit_line = memlock ? std::string(unit_key) : unit_key + std::to_string(priority);
  const std::string pam_line =
      f.user + " - " + (memlock ? std::string("memlock unlimited") : "rtprio " + std::to_string(priority));
  const char* what = memlock ? "memlock" : "rtprio";
  if (f.process.measured) {
    const LimitSetting& s = memlock ? f.process.memlock_bytes : f.process.rtprio;
    it.finding =
        std::string(what) + " of this process (user " + f.user + "): " + show(s, memlock ? " B" : "");
    if (!enough(s)) {
      it.verdict = Verdict::kFail;
      it.finding += ", want " + want;
      it.fix = "'" + pam_line + "' in /etc/security/limits.d/tandem.conf (log in again); the unit sets " +
               unit_line + " itself";
    }
    return it;
  }
  if (f.unit.path) {
    const LimitSetting& s = memlock ? f.unit.memlock_bytes : f.unit.rtprio;
    it.finding = std::string(what) + " of " + *f.unit.path + ": " + show(s, memlock ? " B" : "");
    if (!enough(s)) {
      it.verdict = Verdict::kFail;
      it.finding += ", want " + want + " (systemd does not read limits.conf)";
      it.fix = unit_line + " in [Service] (systemctl edit tandem-rt@.service), then systemctl daemon-reload";
    }
    return it;
  }
  if (!f.user_exists) {
    it.verdict = Verdict::kWarn;
    it.finding = "no user " + f.user + " in /etc/passwd and no tandem-rt@.service (package not installed?)";
    it.fix = "install the tandem package: it creates the user, and its tandem-rt@.service sets " + unit_line +
             "; to run tandem-rt by hand, '" + pam_line + "' in /etc/security/limits.d/tandem.conf";
    return it;
  }
  it.finding = std::string(what) + " for " + f.user + " in limits.conf/limits.d: " +
               show(memlock ? f.pam.memlock_kib : f.pam.rtprio, memlock ? " KiB" : "");
  if (!enough(memlock ? f.pam.memlock_kib : f.pam.rtprio)) {
    it.verdict = Verdict::kWarn;
    it.finding += ", want " + want + " (no tandem-rt@.service found, which would set its own)";
    it.fix = "'" + pam_line + "' in /etc/security/limits.d/tandem.conf; the unit sets " + unit_line +
             " (systemd does not read limits.conf)";
  }
  return it;
}

}  // namespace

const char* verdict_name(Verdict v) noexcept {
  switch (v) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kWarn:
      return "warn";
    case Verdict::kFail:
      return "fail";
  }
  return "?";
}

CpuSet control_cpus(const HostFacts& facts) {
  return set_union({facts.core}, smt_siblings(facts));
}

CpuSet housekeeping_cpus(const HostFacts& facts) {
  return set_difference(online_cpus(facts), control_cpus(facts));
}

std::string kernel_cmdline_to_add(const HostFacts& f) {
  std::string out;
  const auto add = [&](const std::string& p) {
    if (!p.empty()) out += (out.empty() ? "" : " ") + p;
  };
  add(param_to_add(f, "isolcpus", isolcpus_coverage(f).cpus));
  const Coverage nohz = nohz_coverage(f);
  add(param_to_add(f, "nohz_full", nohz.cpus));
  add(param_to_add(f, "rcu_nocbs", set_union(rcu_nocbs_cpus(f), nohz.cpus.value_or(CpuSet{}))));
  return out;
}

std::vector<Item> judge_host(const HostFacts& f, const Target& target) {
  std::vector<Item> items;
  items.push_back(judge_kernel(f));
  const std::string single_iso = param_to_add(f, "isolcpus", CpuSet{});
  items.push_back(judge_isolation("isolcpus", isolcpus_coverage(f), f, single_iso, ""));
  const Coverage nohz = nohz_coverage(f);
  Item nohz_item = judge_isolation("nohz_full", nohz, f, param_to_add(f, "nohz_full", CpuSet{}), "");
  if (!f.nohz_full && nohz_item.verdict == Verdict::kOk) {
    // On the command line, but the kernel has no NO_HZ_FULL (no sysfs file): ignored.
    nohz_item.verdict = Verdict::kWarn;
    nohz_item.finding += ", but no /sys/devices/system/cpu/nohz_full: this kernel ignores it";
    nohz_item.fix = "a kernel built with CONFIG_NO_HZ_FULL";
  }
  items.push_back(nohz_item);
  Coverage rcu{rcu_nocbs_cpus(f), "rcu_nocbs= on /proc/cmdline"};
  if (const auto v = f.cmdline ? cmdline_param(*f.cmdline, "rcu_nocbs") : std::nullopt) {
    rcu.source = "/proc/cmdline rcu_nocbs=" + *v;
  } else {
    rcu.source = "no rcu_nocbs= on /proc/cmdline";
  }
  const bool by_nohz = nohz.cpus && contains(*nohz.cpus, f.core) && f.nohz_full;
  items.push_back(judge_isolation("rcu_nocbs", rcu, f, param_to_add(f, "rcu_nocbs", CpuSet{}),
                                  by_nohz ? "implied by nohz_full" : ""));
  items.push_back(judge_governor(f));
  items.push_back(judge_smt(f));
  for (const CanFact& c : f.can) items.push_back(judge_can(c, f));
  items.push_back(judge_thp(f));
  items.push_back(judge_swap(f));
  items.push_back(judge_rt_throttling(f));
  items.push_back(judge_limit("memlock", f, true, target.priority));
  items.push_back(judge_limit("rtprio", f, false, target.priority));
  return items;
}

Item judge_latency(const CyclictestResult& r, const Target& target) {
  Item it{"latency", Verdict::kOk, "", ""};
  if (!r.ran) {
    it.verdict = Verdict::kWarn;
    it.finding = "not measured: " + r.error;
    if (r.error.find("rt-tests") != std::string::npos) it.fix = "apt install rt-tests";
    return it;
  }
  const std::int64_t period = target.period_us;
  const std::uint64_t lost_ok = std::max<std::uint64_t>(2, r.expected_wakeups / 1000);
  it.finding =
      "cyclictest " + std::to_string(static_cast<long long>(r.seconds)) + " s on " + cpu_word(r.core) + " (" +
      r.sched + "): p50 " + std::to_string(r.p50_us) + " us, p99 " + std::to_string(r.p99_us) + " us, max " +
      std::to_string(r.max_us) + " us against a period of " + std::to_string(period) + " us; " +
      std::to_string(r.lost_wakeups) + " of " + std::to_string(r.expected_wakeups) + " wake-ups lost";
  const std::string tune = "the warnings above first (kernel, isolation, governor, IRQs)";
  if (r.max_us > period) {
    it.verdict = Verdict::kFail;
    it.finding += ": a wake-up later than a whole period misses the cycle";
    it.fix = tune;
  } else if (!r.fifo) {
    it.verdict = Verdict::kWarn;
    it.finding += ": measured without SCHED_FIFO, so not the loop's conditions";
    it.fix = "run as root (or with CAP_SYS_NICE and CAP_IPC_LOCK)";
  } else if (2 * r.max_us > period || r.lost_wakeups > lost_ok) {
    it.verdict = Verdict::kWarn;
    it.finding += ": beyond half a period leaves the cycle less than half its budget";
    it.fix = tune;
  }
  return it;
}

int count(const std::vector<Item>& items, Verdict v) noexcept {
  return static_cast<int>(
      std::count_if(items.begin(), items.end(), [v](const Item& i) { return i.verdict == v; }));
}

}  // namespace tandem::host
