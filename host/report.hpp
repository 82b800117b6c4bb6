#pragma once
// The report of tandem-host-check: one line per item with its verdict, the
// finding, and the fix under it; then the kernel command line to add. The
// same content as JSON for tools (--json).
#include <optional>
#include <string>
#include <vector>

#include "host/cyclictest.hpp"
#include "host/host_fix.hpp"
#include "host/verdicts.hpp"

namespace tandem::host {

struct Report {
  std::string root;  ///< "/" or the captured tree
  Target target;
  std::vector<std::string> can_ifaces;
  std::vector<Item> items;  ///< judge_host() and, if measured, judge_latency()
  std::optional<CyclictestResult> latency;
  std::string latency_skipped;  ///< why there is no latency item ("--no-latency")
  std::string cmdline_to_add;   ///< kernel_cmdline_to_add()
  bool fix_mode = false;
  std::vector<FixAction> fixes;  ///< what --fix wrote (or tried to)
};

/// 0 when no item fails, 1 otherwise (warnings never fail).
[[nodiscard]] int exit_code(const Report& report) noexcept;

[[nodiscard]] std::string format_text(const Report& report);
[[nodiscard]] std::string format_json(const Report& report);

}  // namespace tandem::host
