// tandem-host-check: reports what matters on this host for the vehicle's
// 1 kHz loop, each item with its verdict (ok / warn / fail) and its fix, and
// runs a short cyclictest on the control core (docs/host-check.md).
//   tandem-host-check --vehicle config/vehicles/romeo.toml [--seconds 5]
//   tandem-host-check --core 2 --period-us 1000 --can can0 can1 [--no-latency]
//   tandem-host-check --root tests/host/data/rt-host --core 2 --can can0 [--fix] [--json FILE]
// Exit 0: nothing fails (warnings allowed); 1: something fails; 2: bad arguments.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>

#include "drivers/can/bus_layout.hpp"
#include "host/cyclictest.hpp"
#include "host/host_facts.hpp"
#include "host/host_fix.hpp"
#include "host/report.hpp"
#include "host/verdicts.hpp"
#include "schema/config_error.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace {

constexpr int kBadArguments = 2;

int usage_error(const std::string& message) {
  std::fprintf(stderr, "tandem-host-check: %s\n", message.c_str());
  return kBadArguments;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tandem;
  CLI::App app{"tandem-host-check: is this host fit for the vehicle's 1 kHz loop? (docs/host-check.md)"};
  std::string vehicle_file, root = "/", json_file, latency_from;
  int core = -1, priority = 80, seconds = 5;
  std::int64_t period_us = 1000;
  std::vector<std::string> can;
  bool no_latency = false, fix = false;
  std::string user = "tandem";

  auto* veh =
      app.add_option("--vehicle", vehicle_file, "vehicle file: control core, period, priority, CAN buses")
          ->check(CLI::ExistingFile);
  auto* core_opt =
      app.add_option("--core", core, "control core (without --vehicle)")->check(CLI::Range(0, 4095));
  auto* period_opt =
      app.add_option("--period-us", period_us, "control period, us (without --vehicle; default 1000)")
          ->check(CLI::Range(100, 1'000'000));
  auto* prio_opt = app.add_option("--priority", priority, "control thread's SCHED_FIFO priority (default 80)")
                       ->check(CLI::Range(1, 99));
  auto* can_opt = app.add_option("--can", can, "CAN interfaces (without --vehicle), e.g. can0 can1");
  veh->excludes(core_opt)->excludes(period_opt)->excludes(prio_opt)->excludes(can_opt);
  app.add_option("--root", root, "read /proc, /sys and /etc under DIR (a captured tree) instead of /");
  app.add_option("--json", json_file, "also write the report as JSON to FILE");
  app.add_flag("--no-latency", no_latency, "skip the cyclictest run");
  auto* seconds_opt =
      app.add_option("--seconds", seconds, "cyclictest length, s (default 5)")->check(CLI::Range(1, 3600));
  app.add_option("--latency-from", latency_from,
                 "judge a captured cyclictest --json file instead of running cyclictest")
      ->check(CLI::ExistingFile);
  app.add_option("--user", user, "the user tandem-rt runs as (default tandem)");
  app.add_flag("--fix", fix, "apply the run-time fixes (governor, THP, CAN IRQ affinity), then check again");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kBadArguments;
  }

  host::Report report;
  report.root = root;
  try {
    if (!vehicle_file.empty()) {
      const vehicle::VehicleConfig v = vehicle::load_vehicle(vehicle_file);
      const drivers::BusLayout layout = vehicle::load_vehicle_can(v);
      core = v.rt.core;
      period_us = v.rt.period_ns / 1000;
      priority = v.rt.priority;
      for (const auto& b : layout.buses) can.push_back(b.interface);
    } else if (core < 0) {
      return usage_error("give --vehicle FILE, or --core N [--period-us P] [--can IFACE...]");
    }
  } catch (const schema::ConfigError& e) {
    return usage_error(std::string("--vehicle: ") + e.what());
  } catch (const std::exception& e) {
    return usage_error("--vehicle " + vehicle_file + ": " + e.what());
  }
  report.target = {core, period_us, priority};
  report.can_ifaces = can;

  try {
    host::HostQuery q{root, core, can, user, true};
    host::HostFacts facts = host::read_host_facts(q);
    if (facts.cpus_online) {
      const auto online = host::online_cpus(facts);
      if (!host::contains(online, core)) {
        return usage_error("control core " + std::to_string(core) + " is not an online CPU of this host (" +
                           *facts.cpus_online + ")");
      }
    }
    if (fix) {
      report.fix_mode = true;
      report.fixes = host::plan_fixes(facts);
      host::apply_fixes(report.fixes, root);
      facts = host::read_host_facts(q);  // the report shows the host as the fixes left it
    }
    report.items = host::judge_host(facts, report.target);
    report.cmdline_to_add = host::kernel_cmdline_to_add(facts);
    if (!latency_from.empty()) {
      std::ifstream in(latency_from);
      std::stringstream ss;
      ss << in.rdbuf();
      // The run's own length (its -D) unless --seconds says otherwise.
      report.latency =
          host::parse_cyclictest_json(ss.str(), period_us, seconds_opt->count() > 0 ? seconds : 0);
      report.latency->sched = "captured " + latency_from + (report.latency->fifo ? ", SCHED_FIFO" : "");
    } else if (no_latency) {
      report.latency_skipped = "--no-latency";
    } else if (!facts.live) {
      report.latency_skipped =
          "--root: a captured tree has no latency to measure (--latency-from FILE judges one)";
    } else {
      report.latency = host::run_cyclictest(core, period_us, seconds);
    }
    if (report.latency) report.items.push_back(host::judge_latency(*report.latency, report.target));
  } catch (const std::exception& e) {
    // Bad input (a root, a captured file) or a host the reader cannot make
    // sense of: either way no verdict, and never a pass.
    return usage_error(e.what());
  }

  std::fputs(host::format_text(report).c_str(), stdout);
  if (!json_file.empty()) {
    std::ofstream out(json_file);
    out << host::format_json(report);
    if (!out) return usage_error("--json " + json_file + ": cannot write");
  }
  return host::exit_code(report);
}
