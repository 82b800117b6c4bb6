#pragma once
// --fix: only what is safe to change on a running host (docs/host-check.md):
// the control CPUs' frequency governor -> performance, transparent
// hugepages -> madvise, and the CAN IRQs' affinity -> the housekeeping
// CPUs. Never: swapoff (forces every swapped page back in, which can stall
// the machine or wake the OOM killer), RT throttling (a guard the loop never
// meets), the limits (the unit sets them), the kernel and its command line
// (a reboot; printed instead). Under --root the writes go into the captured
// tree, which is how this is tested.
#include <filesystem>
#include <string>
#include <vector>

#include "host/host_facts.hpp"

namespace tandem::host {

struct FixAction {
  std::string item;  ///< the Item id it fixes
  std::string path;  ///< absolute path on the host ("/proc/irq/42/smp_affinity_list")
  std::string value;
  bool applied = false;
  std::string error;  ///< why the write failed (permissions, EINVAL from the kernel)
};

/// What --fix would write, from the facts alone (pure).
[[nodiscard]] std::vector<FixAction> plan_fixes(const HostFacts& facts);

/// Writes each action's value to root/path; a failed write is recorded in the
/// action and does not stop the others.
void apply_fixes(std::vector<FixAction>& actions, const std::filesystem::path& root);

}  // namespace tandem::host
