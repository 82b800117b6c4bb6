#pragma once
// Facts -> verdicts: pure functions, one rule per item (docs/host-check.md
// gives each rule and why). `fail` = the loop cannot keep its 1 kHz
// guarantee on this host as it is; `warn` = a known source of latency or a
// setting this tool cannot confirm; warnings never fail the check.
#include <cstdint>
#include <string>
#include <vector>

#include "host/cyclictest.hpp"
#include "host/host_facts.hpp"

namespace tandem::host {

enum class Verdict { kOk, kWarn, kFail };
[[nodiscard]] const char* verdict_name(Verdict v) noexcept;

struct Item {
  std::string id;  ///< stable: kernel, isolcpus, nohz_full, rcu_nocbs, governor, smt, can_irq.<iface>, thp,
                   ///< swap, rt_throttling, memlock, rtprio, latency
  Verdict verdict = Verdict::kOk;
  std::string finding;  ///< what was found, with the figures
  std::string fix;      ///< the exact command or kernel parameter; empty when nothing is to be done
};

/// What the host is checked for: the vehicle's control core, period and priority.
struct Target {
  int core = 1;
  std::int64_t period_us = 1000;
  int priority = 80;  ///< the control thread's SCHED_FIFO priority (rtprio must allow it)
};

/// Every item but the latency, in a fixed order.
[[nodiscard]] std::vector<Item> judge_host(const HostFacts& facts, const Target& target);

/// The cyclictest item: ok when the worst wake-up is within half a period
/// under SCHED_FIFO with no wake-up lost, warn when it is within one period
/// (or ran without SCHED_FIFO, which measures nothing real-time), fail beyond.
[[nodiscard]] Item judge_latency(const CyclictestResult& result, const Target& target);

/// The CPUs that must be isolated: the control core and its SMT siblings.
[[nodiscard]] CpuSet control_cpus(const HostFacts& facts);
/// The CPUs left for housekeeping (IRQs, tandem-side, the rest): online minus control_cpus.
[[nodiscard]] CpuSet housekeeping_cpus(const HostFacts& facts);

/// The kernel parameters to add so that isolcpus, nohz_full and rcu_nocbs
/// cover control_cpus(), each merged with what the command line already
/// has ("isolcpus=2,3 nohz_full=2,3 rcu_nocbs=2,3"); "" when all cover it.
[[nodiscard]] std::string kernel_cmdline_to_add(const HostFacts& facts);

[[nodiscard]] int count(const std::vector<Item>& items, Verdict v) noexcept;

}  // namespace tandem::host
