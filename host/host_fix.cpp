#include "host/host_fix.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "host/verdicts.hpp"

namespace tandem::host {

std::vector<FixAction> plan_fixes(const HostFacts& f) {
  std::vector<FixAction> out;
  for (const auto& g : f.governors) {
    const bool offers = !g.available || g.available->find("performance") != std::string::npos;
    if (g.governor && *g.governor != "performance" && offers) {
      out.push_back({"governor",
                     "/sys/devices/system/cpu/cpu" + std::to_string(g.cpu) + "/cpufreq/scaling_governor",
                     "performance", false, ""});
    }
  }
  const CpuSet ctrl = control_cpus(f);
  const std::string hk = format_cpu_list(housekeeping_cpus(f));
  for (const CanFact& c : f.can) {
    for (const IrqFact& q : c.irqs) {
      if (!q.smp_affinity_list || hk.empty()) continue;
      const auto aff = parse_cpu_list(*q.smp_affinity_list, static_cast<int>(online_cpus(f).size()));
      if (aff && set_difference(*aff, ctrl) == *aff) continue;  // already off the control CPUs
      out.push_back(
          {"can_irq." + c.iface, "/proc/irq/" + std::to_string(q.irq) + "/smp_affinity_list", hk, false, ""});
    }
  }
  if (f.thp_enabled && f.thp_enabled->find("[always]") != std::string::npos) {
    out.push_back({"thp", "/sys/kernel/mm/transparent_hugepage/enabled", "madvise", false, ""});
  }
  return out;
}

void apply_fixes(std::vector<FixAction>& actions, const std::filesystem::path& root) {
  for (FixAction& a : actions) {
    errno = 0;
    std::ofstream out(under_root(root, a.path), std::ios::out | std::ios::trunc);
    if (out) {
      out << a.value << '\n';
      out.flush();
    }
    // sysfs and procfs report a refused value on the write itself.
    if (!out) {
      a.error = std::strerror(errno != 0 ? errno : EIO);
    } else {
      a.applied = true;
    }
  }
}

}  // namespace tandem::host
