#pragma once
// The facts about a host that matter for the 1 kHz loop, read from a root
// directory: "/" for the live system, or a captured tree of the same
// /proc, /sys and /etc files (tests/host/data/) so that every rule can be
// tested without that host. Reading never judges: verdicts.hpp turns facts
// into verdicts. Files are kept as their (trimmed) text, so a fact is what
// the kernel said, and a missing file is a fact too (std::nullopt).
// Run before any real-time thread exists; allocation and I/O are fine here.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tandem::host {

/// Sorted, unique CPU numbers.
using CpuSet = std::vector<int>;

/// A kernel CPU list ("2", "0-3", "1,3-5", "all"); `n_cpus` resolves "all".
/// The words isolcpus= takes as flags (nohz, domain, managed_irq) are skipped.
/// @returns std::nullopt on any other token (the caller says it cannot judge).
[[nodiscard]] std::optional<CpuSet> parse_cpu_list(std::string_view text, int n_cpus);
/// The shortest kernel CPU list of a set ("1-3,6"); "" for the empty set.
[[nodiscard]] std::string format_cpu_list(const CpuSet& cpus);
[[nodiscard]] bool contains(const CpuSet& cpus, int cpu) noexcept;
[[nodiscard]] CpuSet set_union(const CpuSet& a, const CpuSet& b);
[[nodiscard]] CpuSet set_difference(const CpuSet& a, const CpuSet& b);

/// The value of `key=` on a kernel command line (the last one wins, as in
/// the kernel); the arguments after "--" belong to init and are ignored.
[[nodiscard]] std::optional<std::string> cmdline_param(std::string_view cmdline, std::string_view key);

/// One interrupt line of /proc/interrupts.
struct IrqLine {
  int irq = -1;
  std::string names;  ///< the text after the per-CPU counts: chip, hwirq, action names
};
/// Lines of /proc/interrupts that name `iface` as a word ("can0", "can0-rx"; not "can01").
[[nodiscard]] std::vector<IrqLine> irqs_naming(std::string_view proc_interrupts, std::string_view iface);

struct IrqFact {
  int irq = -1;
  std::string source;                            ///< how it was found ("/proc/interrupts: ..." or sysfs)
  std::optional<std::string> smp_affinity_list;  ///< /proc/irq/N/smp_affinity_list
  std::optional<std::string> effective_affinity_list;  ///< /proc/irq/N/effective_affinity_list
};

struct CanFact {
  std::string iface;
  bool simulated = false;  ///< a "sim:" bus of tandem-sim: no hardware, no IRQ
  bool present = false;    ///< /sys/class/net/<iface> exists
  std::vector<IrqFact> irqs;
};

/// One resource limit as configured for the user.
struct LimitSetting {
  enum class Kind { kUnset, kUnlimited, kValue };
  Kind kind = Kind::kUnset;
  std::uint64_t value =
      0;               ///< in the unit of the source: KiB (limits.conf), bytes (unit, getrlimit), priority
  std::string source;  ///< "file:line", "getrlimit"
};

/// The soft limits pam_limits gives `user` from limits.conf and limits.d/*.conf:
/// a user entry beats a group entry beats "*"; among equals the later line
/// wins (limits.conf first, then limits.d in name order); a soft limit above
/// the hard one is lowered to it, as pam_limits does. `groups` are the
/// user's group names (primary and supplementary).
struct PamLimits {
  LimitSetting memlock_kib;
  LimitSetting rtprio;
};
struct LimitsFile {
  std::string name;  ///< for "file:line" in the findings
  std::string text;
};
[[nodiscard]] PamLimits pam_limits_for(const std::vector<LimitsFile>& files, std::string_view user,
                                       const std::vector<std::string>& groups);

/// LimitMEMLOCK= / LimitRTPRIO= of a systemd unit (soft part of "soft:hard").
struct UnitLimits {
  std::optional<std::string> path;  ///< the unit file read, if any
  LimitSetting memlock_bytes;
  LimitSetting rtprio;
};
[[nodiscard]] UnitLimits unit_limits_from(std::string_view unit_text, const std::string& path);

/// RLIMIT_MEMLOCK / RLIMIT_RTPRIO of this process: measured only on the live
/// system and only when it runs as the checked user.
struct ProcessLimits {
  bool measured = false;
  LimitSetting memlock_bytes;
  LimitSetting rtprio;
};

struct HostFacts {
  std::filesystem::path root;
  bool live = false;                         ///< root is "/": uname() and getrlimit() describe the same host
  int core = -1;                             ///< the control core the facts were read for
  std::optional<std::string> sys_realtime;   ///< /sys/kernel/realtime
  std::optional<std::string> proc_version;   ///< /proc/version
  std::optional<std::string> uname_version;  ///< uname -v (live only)
  std::optional<std::string> cmdline;        ///< /proc/cmdline
  std::optional<std::string> cpus_online;    ///< /sys/devices/system/cpu/online
  std::optional<std::string> isolated;       ///< /sys/devices/system/cpu/isolated
  std::optional<std::string> nohz_full;      ///< /sys/devices/system/cpu/nohz_full ("(null)" when unset)
  std::optional<std::string> thread_siblings;  ///< cpuN/topology/thread_siblings_list of the control core
  /// scaling_governor of the control core and of each SMT sibling, by CPU.
  struct Governor {
    int cpu = -1;
    std::optional<std::string> governor;
    std::optional<std::string> available;  ///< scaling_available_governors
  };
  std::vector<Governor> governors;
  std::vector<CanFact> can;
  std::optional<std::string> thp_enabled;    ///< /sys/kernel/mm/transparent_hugepage/enabled
  std::optional<std::string> swaps;          ///< /proc/swaps
  std::optional<std::string> rt_runtime_us;  ///< /proc/sys/kernel/sched_rt_runtime_us
  std::optional<std::string> rt_period_us;   ///< /proc/sys/kernel/sched_rt_period_us
  std::string user;                          ///< the user tandem-rt runs as ("tandem")
  bool user_exists = false;                  ///< in <root>/etc/passwd
  PamLimits pam;
  UnitLimits unit;
  ProcessLimits process;
};

struct HostQuery {
  std::filesystem::path root = "/";
  int core = 1;
  std::vector<std::string> can_ifaces;  ///< "can0", or "sim:<bus>" (kept, marked simulated)
  std::string user = "tandem";
  /// Read getrlimit() when this process runs as `user` on the live system.
  bool measure_process_limits = true;
};

/// Where a /proc or /sys path lives under a root ("/proc/swaps" -> root/proc/swaps).
[[nodiscard]] std::filesystem::path under_root(const std::filesystem::path& root, std::string_view abs_path);

/// Reads every fact; missing files are facts, not errors.
/// @throws tandem::Error (kUsage) if `root` is not a directory or the core is negative.
[[nodiscard]] HostFacts read_host_facts(const HostQuery& query);

/// The CPUs the host has online (from /sys/devices/system/cpu/online, else
/// just the control core), and the control core's SMT siblings (itself excluded).
[[nodiscard]] CpuSet online_cpus(const HostFacts& facts);
[[nodiscard]] CpuSet smt_siblings(const HostFacts& facts);

}  // namespace tandem::host
