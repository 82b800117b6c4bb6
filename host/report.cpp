#include "host/report.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace tandem::host {

int exit_code(const Report& r) noexcept {
  return count(r.items, Verdict::kFail) > 0 ? 1 : 0;
}

std::string format_text(const Report& r) {
  std::string out = "tandem-host-check: control core " + std::to_string(r.target.core) + ", period " +
                    std::to_string(r.target.period_us) + " us, priority " +
                    std::to_string(r.target.priority) + ", CAN";
  if (r.can_ifaces.empty()) out += " (none)";
  for (const auto& c : r.can_ifaces) out += " " + c;
  out += ", root " + r.root + "\n";
  if (r.fix_mode) {
    if (r.fixes.empty()) out += "--fix: nothing to change at run time\n";
    for (const FixAction& a : r.fixes) {
      out += "--fix: " + std::string(a.applied ? "wrote" : "FAILED to write") + " " + a.value + " to " +
             a.path + (a.applied ? "" : " (" + a.error + ")") + "\n";
    }
    out +=
        "--fix: not changed (docs/host-check.md): swap, RT throttling, limits, kernel and its command line\n";
  }
  // One column for the findings, wide enough for the longest id ("can_irq.sim:romeo_arm_a").
  std::size_t id_width = 16;
  for (const Item& it : r.items) id_width = std::max(id_width, it.id.size());
  const std::string indent(id_width + 8, ' ');
  const auto head = [&](const std::string& verdict, const std::string& id) {
    std::string h =
        "[" + verdict + std::string(4 - std::min<std::size_t>(4, verdict.size()), ' ') + "] " + id;
    return h + std::string(indent.size() - std::min(indent.size(), h.size()), ' ');
  };
  for (const Item& it : r.items) {
    out += head(verdict_name(it.verdict), it.id) + it.finding + "\n";
    if (!it.fix.empty()) out += indent + "fix: " + it.fix + "\n";
  }
  if (!r.latency_skipped.empty()) out += head("skip", "latency") + r.latency_skipped + "\n";
  if (!r.cmdline_to_add.empty()) {
    out += "kernel command line to add: " + r.cmdline_to_add +
           " (GRUB_CMDLINE_LINUX in /etc/default/grub, update-grub, reboot)\n";
  }
  out += "summary: " + std::to_string(count(r.items, Verdict::kFail)) + " fail, " +
         std::to_string(count(r.items, Verdict::kWarn)) + " warn, " +
         std::to_string(count(r.items, Verdict::kOk)) + " ok\n";
  return out;
}

std::string format_json(const Report& r) {
  nlohmann::json j;
  j["root"] = r.root;
  j["core"] = r.target.core;
  j["period_us"] = r.target.period_us;
  j["priority"] = r.target.priority;
  j["can"] = r.can_ifaces;
  j["items"] = nlohmann::json::array();
  for (const Item& it : r.items) {
    j["items"].push_back(
        {{"id", it.id}, {"verdict", verdict_name(it.verdict)}, {"finding", it.finding}, {"fix", it.fix}});
  }
  if (r.latency && r.latency->ran) {
    const CyclictestResult& c = *r.latency;
    j["latency"] = {{"sched", c.sched},
                    {"seconds", c.seconds},
                    {"core", c.core},
                    {"p50_us", c.p50_us},
                    {"p99_us", c.p99_us},
                    {"p999_us", c.p999_us},
                    {"max_us", c.max_us},
                    {"wakeups", c.wakeups},
                    {"expected_wakeups", c.expected_wakeups},
                    {"lost_wakeups", c.lost_wakeups},
                    {"kernel_realtime", c.kernel_realtime}};
  } else if (!r.latency_skipped.empty()) {
    j["latency"] = {{"skipped", r.latency_skipped}};
  }
  j["kernel_cmdline_to_add"] = r.cmdline_to_add;
  if (r.fix_mode) {
    j["fixes"] = nlohmann::json::array();
    for (const FixAction& a : r.fixes) {
      j["fixes"].push_back({{"item", a.item},
                            {"path", a.path},
                            {"value", a.value},
                            {"applied", a.applied},
                            {"error", a.error}});
    }
  }
  j["fail"] = count(r.items, Verdict::kFail);
  j["warn"] = count(r.items, Verdict::kWarn);
  j["ok"] = count(r.items, Verdict::kOk);
  return j.dump(1) + "\n";
}

}  // namespace tandem::host
