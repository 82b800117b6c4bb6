#include "apps/tandem-rt/summary.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

namespace tandem::apps {
namespace {

std::string row(std::string_view name, const rt::Percentiles& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%-9.*s%10.1f%10.1f%10.1f%10.1f%10.2f\n", static_cast<int>(name.size()),
                name.data(), p.p50_ns / 1e3, p.p99_ns / 1e3, p.p999_ns / 1e3, p.max_ns / 1e3,
                p.mean_ns / 1e3);
  return buf;
}

}  // namespace

std::string timing_summary(const RunFacts& run, const shm::TelemetryRegion& t,
                           const robot::ControlLoop& loop) {
  const rt::GuardCounts g = loop.rt_counts();
  std::string s = "tandem-rt " + run.vehicle + ": " + std::to_string(t.status.cycles.load()) + " cycles in ";
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.1f s", run.seconds);
  s.append(secs).append(", ").append(run.rights.summary()).append("\n");
  s += "phase        p50 us    p99 us  p99.9 us    max us   mean us\n";
  for (std::size_t i = 0; i < rt::kPhaseCount; ++i) {
    s += row(rt::phase_name(static_cast<rt::Phase>(i)), rt::percentiles(t.timing.hist[i]));
  }
  s += "overruns " + std::to_string(loop.clock().overruns()) + " (max consecutive " +
       std::to_string(t.status.max_consecutive_overruns.load()) + ", skipped periods " +
       std::to_string(loop.clock().skipped_periods()) + "), telemetry dropped " +
       std::to_string(t.ring.dropped()) + ", gains version " + std::to_string(t.status.gains_version.load()) +
       "\n";
  const rt::ThreadUsage u = loop.rt_usage();
  s += "RT thread after start: " + std::to_string(u.minor_faults) + " minor / " +
       std::to_string(u.major_faults) + " major page faults, " + std::to_string(u.voluntary_switches) +
       " voluntary (sleeps: at most one per cycle) / " + std::to_string(u.involuntary_switches) +
       " involuntary context switches\n";
  s += "RT section after start: " + std::to_string(g.allocations) + " allocations, " +
       std::to_string(g.frees) + " frees, " + std::to_string(g.locks) + " locks" +
       (rt::locks_counted() ? "" : " (locks not counted in this build)") + "\n";
  return s;
}

std::string timing_json(const RunFacts& run, const shm::TelemetryRegion& t, const robot::ControlLoop& loop) {
  nlohmann::json j;
  j["vehicle"] = run.vehicle;
  j["seconds"] = run.seconds;
  j["cycles"] = t.status.cycles.load();
  j["rights"] = {{"fifo", run.rights.fifo_set},
                 {"priority", run.rights.priority},
                 {"core", run.rights.core},
                 {"pinned", run.rights.affinity_set},
                 {"memory_locked", run.rights.memory_locked},
                 {"missing", run.rights.missing}};
  for (std::size_t i = 0; i < rt::kPhaseCount; ++i) {
    const auto p = rt::percentiles(t.timing.hist[i]);
    j["phases"][std::string(rt::phase_name(static_cast<rt::Phase>(i)))] = {
        {"count", p.count},           {"p50_us", p.p50_ns / 1e3}, {"p99_us", p.p99_ns / 1e3},
        {"p999_us", p.p999_ns / 1e3}, {"max_us", p.max_ns / 1e3}, {"mean_us", p.mean_ns / 1e3}};
    // The histogram itself (non-empty bins as [bin, count]), for plots
    // (scripts/timing-budget): the last bin holds everything beyond the range.
    const rt::Histogram& h = t.timing.hist[i];
    nlohmann::json bins = nlohmann::json::array();
    for (std::size_t b = 0; b < rt::kHistogramBins; ++b) {
      if (h.bin(b) != 0) bins.push_back({b, h.bin(b)});
    }
    j["histograms"][std::string(rt::phase_name(static_cast<rt::Phase>(i)))] = {
        {"bin_width_ns", h.bin_width_ns()}, {"bins", std::move(bins)}};
  }
  const rt::GuardCounts g = loop.rt_counts();
  j["overruns"] = loop.clock().overruns();
  j["skipped_periods"] = loop.clock().skipped_periods();
  j["grid_periods"] = loop.clock().grid_periods();
  j["telemetry_dropped"] = t.ring.dropped();
  j["rt_allocations"] = g.allocations;
  j["rt_frees"] = g.frees;
  j["rt_locks"] = g.locks;
  const rt::ThreadUsage u = loop.rt_usage();
  j["rt_minor_faults"] = u.minor_faults;
  j["rt_major_faults"] = u.major_faults;
  j["rt_voluntary_switches"] = u.voluntary_switches;
  j["rt_involuntary_switches"] = u.involuntary_switches;
  const robot::SafeEnd end = loop.safe_end();
  j["safe_stop"] = {{"end", end == robot::SafeEnd::kConfirmed      ? "confirmed"
                            : end == robot::SafeEnd::kNodesStopped ? "nmt-stop"
                                                                   : "none"},
                    {"cycles", loop.safe_stop_cycles()}};
  return j.dump(2) + "\n";
}

}  // namespace tandem::apps
