// tandem-rt: the controller process of one vehicle (docs/rt.md).
// Main thread: load the vehicle file, create the shared memory, build the
// loop, set up and start the RT thread, then wait for SIGINT/SIGTERM or the
// requested duration; the loop drives to the safe state before it ends.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/tandem-rt/exit_codes.hpp"
#include "apps/tandem-rt/summary.hpp"
#include "apps/tandem-rt/usage.hpp"
#include "ipc/shm_layout.hpp"
#include "preflight/vehicle_check.hpp"
#include "robot/can_robot_bus.hpp"
#include "robot/control_loop.hpp"
#include "robot/robot_io.hpp"
#include "robot/task_report.hpp"
#include "robot/team_inbox.hpp"
#include "robot/team_task.hpp"
#include "robot/wbc_controller.hpp"
#include "rt/guard.hpp"
#include "rt/instance_lock.hpp"
#include "rt/periodic_clock.hpp"
#include "rt/rt_thread.hpp"
#include "rt/shm_region.hpp"
#include "scene/scene_file.hpp"
#include "schema/config_error.hpp"
#include "team/team_file.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::apps {
namespace {

struct Options {
  std::string vehicle = "config/vehicles/romeo.toml";
  double seconds = 0.0;  ///< 0 = until SIGINT/SIGTERM
  bool check_rt = false;
  std::optional<std::string> name;
  std::optional<std::string> rights;
  std::optional<int> core;
  std::optional<int> priority;
  std::optional<int> overrun_limit;
  std::string timing_json;
  std::string io = "can";
  std::string scene;
  std::string team;
  std::optional<double> team_start_s;
  std::string clock = "realtime";
  std::string task_json;
  bool exit_when_done = false;
  bool print_schema = false;
  std::string validate;  ///< --validate VEHICLE_FILE
};

/// CLOCK_REALTIME, s since the epoch: the team clock on the real-time clock.
double realtime_s() {
  return static_cast<double>(rt::realtime_ns()) * 1e-9;
}

rt::RtSetup rt_setup(const vehicle::RtSettings& s) {
  rt::RtSetup r;
  r.core = s.core;
  r.priority = s.priority;
  r.policy = s.rights == vehicle::RightsPolicy::kEnforce ? rt::RightsPolicy::kEnforce
                                                         : rt::RightsPolicy::kBestEffort;
  r.cpu_dma_latency_us = s.cpu_dma_latency_us;
  return r;
}

/// Waits for SIGINT, SIGTERM, SIGHUP or SIGQUIT (blocked in every thread), the duration, or the
/// loop ending on its own; returns the signal number or 0. Meanwhile hands
/// any team task tandem-side validated to the controller (`inbox`).
int wait_for_end(const robot::ControlLoop& loop, double seconds, const robot::WbcController* done_when,
                 robot::TeamInbox* inbox, robot::WbcController* wbc) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGQUIT);
  const std::int64_t end_ns = seconds > 0 ? rt::monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9) : 0;
  std::uint64_t posture_exits_seen = 0;
  while (!loop.finished()) {
    if (inbox != nullptr && wbc != nullptr) {
      const std::string line = inbox->poll(*wbc);
      if (!line.empty()) std::cout << "tandem-rt: " << line << "\n" << std::flush;
    }
    if (wbc != nullptr && wbc->posture_exits() != posture_exits_seen) {
      posture_exits_seen = wbc->posture_exits();
      std::cerr << "tandem-rt: warning: the arm's posture left its band: |q_arm - q_nom| up to "
                << wbc->max_posture_rad() << " rad > limits.posture_band_rad = " << wbc->posture_band_rad()
                << " rad (" << posture_exits_seen
                << " times so far; THEORY.md 6.3: the base is not keeping the arm in its good posture, "
                   "e.g. it is saturated or the task turns faster than the base follows)\n"
                << std::flush;
    }
    if (end_ns != 0 && rt::monotonic_ns() >= end_ns) return 0;
    if (done_when != nullptr && done_when->task_done()) return 0;
    const timespec poll{0, 50'000'000};
    const int sig = ::sigtimedwait(&set, nullptr, &poll);
    if (sig > 0) return sig;
  }
  return 0;
}

std::string fault_names(std::uint32_t bits) {
  std::string s;
  for (int k = 0; k < 32; ++k) {
    const std::uint32_t bit = 1U << k;
    if ((bits & bit) == 0) continue;
    const std::string_view name = shm::fault_name(bit);
    s += (s.empty() ? "" : ", ") + (name.empty() ? "bit " + std::to_string(k) : std::string(name));
  }
  return s;
}

/// --rights (CLI11 allows only these two words).
vehicle::RightsPolicy rights_policy(const std::string& word) {
  return word == "enforce" ? vehicle::RightsPolicy::kEnforce : vehicle::RightsPolicy::kBestEffort;
}

UsageFacts usage_facts(const Options& opt) {
  return UsageFacts{opt.io == "null",        !opt.scene.empty(), !opt.team.empty(),
                    opt.clock == "realtime", opt.team_start_s,   realtime_s()};
}

/// --validate: every check, nothing started (preflight/vehicle_check.hpp).
int validate(const Options& opt) {
  preflight::Request r;
  r.vehicle_file = opt.validate;
  r.scene_file = opt.scene;
  r.team_file = opt.team;
  r.name = opt.name;
  r.core = opt.core;
  r.priority = opt.priority;
  if (opt.rights) r.rights = rights_policy(*opt.rights);
  r.io_null = opt.io == "null";
  r.usage_problems = usage_problems(usage_facts(opt));
  const preflight::Result result = preflight::validate(r);
  std::cout << preflight::format_findings(result.findings) << "tandem-rt --validate "
            << preflight::verdict_line(result) << "\n"
            << std::flush;
  return result.problems() == 0 ? rt_exit::kOk : rt_exit::kInvalid;
}

int run(const Options& opt) {
  vehicle::VehicleConfig vehicle;
  drivers::BusLayout layout;
  std::optional<scene::SceneFile> scene;
  std::optional<team::TeamFile> team;
  std::string member;
  try {
    vehicle = vehicle::load_vehicle(opt.vehicle);
    // DESIGN.md "CAN bus budget": a layout whose worst-case load exceeds a
    // bus's limit is refused here, with the per-bus, per-node table.
    layout = vehicle::load_vehicle_can(vehicle);
    member = vehicle.name;  // the name a team file knows it by
    if (opt.name) vehicle::set_instance_name(vehicle, layout, *opt.name);
    vehicle::require_bus_load_within_limits(layout, vehicle.file);
    if (!opt.scene.empty()) scene = scene::load_scene(opt.scene);
    if (!opt.team.empty()) team = team::load_team(opt.team);
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return rt_exit::exit_code(e);
  }
  if (const std::vector<std::string> usage = usage_problems(usage_facts(opt)); !usage.empty()) {
    for (const std::string& u : usage) std::cerr << "tandem-rt: " << u << "\n";
    return rt_exit::kUsage;
  }
  if (opt.rights) vehicle.rt.rights = rights_policy(*opt.rights);
  if (opt.core) vehicle.rt.core = *opt.core;
  if (opt.priority) vehicle.rt.priority = *opt.priority;
  if (opt.overrun_limit) vehicle.rt.overrun_limit = *opt.overrun_limit;

  // Everything the loop touches exists before the thread starts. First the
  // per-vehicle lock: one owner of the vehicle's regions and buses.
  std::optional<rt::InstanceLock> instance;
  std::vector<std::unique_ptr<rt::InstanceLock>> bus_locks;  ///< one per CAN interface, held to the end
  std::optional<rt::ShmRegion> tele_shm;
  std::optional<rt::ShmRegion> gains_shm;
  try {
    instance.emplace(vehicle.name);
    tele_shm.emplace(rt::ShmRegion::create(shm::telemetry_shm_name(vehicle.name), shm::kTelemetryLayout));
    gains_shm.emplace(rt::ShmRegion::create(shm::gains_shm_name(vehicle.name), shm::kGainsLayout));
  } catch (const Error& e) {
    std::cerr << "tandem-rt: " << e.what() << "\n";
    return rt_exit::exit_code(e);
  }
  for (const auto* r : {&*tele_shm, &*gains_shm}) {
    if (r->stale_pid() != 0) {
      std::cerr << "tandem-rt: " << r->name() << ": replaced a stale region of dead writer pid "
                << r->stale_pid() << "\n";
    }
  }
  auto* telemetry = tele_shm->construct<shm::TelemetryRegion>();
  telemetry->timing.init();
  auto* gains = gains_shm->construct<shm::GainsRegion>();
  gains->mailbox.write(shm::GainsMessage{0, vehicle.gains});  // version 1 = the vehicle file's gains
  tele_shm->publish();
  gains_shm->publish();
  // tandem-rt only reads the gains region from now on (tandem-side writes
  // it): its payload read-only here, the header (ready, heartbeat) not.
  try {
    gains_shm->make_read_only_except(&gains_shm->header(), sizeof(rt::ShmHeader));
  } catch (const Error& e) {
    std::cerr << "tandem-rt: " << e.what() << "\n";
    return rt_exit::exit_code(e);
  }

  // --io null: the executive alone (no drives, zero torque). --io can: the
  // vehicle's buses (SocketCAN or tandem-sim's simulated buses) and the
  // whole-body controller running the scene's task (or holding the pose).
  std::unique_ptr<robot::Bus> bus;
  std::unique_ptr<robot::Controller> controller;
  robot::CanRobotBus* can = nullptr;
  robot::WbcController* wbc = nullptr;
  try {
    if (opt.io == "null") {
      bus = std::make_unique<robot::NullBus>();
      controller = std::make_unique<robot::ZeroTorqueController>();
    } else {
      // The controller first: a robot model or task that does not fit the
      // vehicle file is a configuration error, whether the buses are up or not.
      auto w = team ? std::make_unique<robot::WbcController>(vehicle, *team, member)
                    : std::make_unique<robot::WbcController>(vehicle, scene);
      wbc = w.get();
      if (!team && !scene) wbc->await_team();  // holds until tandem-team's task
      if (team && opt.team_start_s) wbc->set_team_start_s(*opt.team_start_s);
      controller = std::move(w);
      // One controller per CAN interface, for the life of the process: two
      // vehicle names (or --name) must not drive one bus.
      for (const auto& b : layout.buses) bus_locks.push_back(rt::lock_can_interface(b.interface, b.name));
      auto c = std::make_unique<robot::CanRobotBus>(layout, vehicle.rt.feedback_timeout_cycles());
      if (opt.clock != "plant")
        // At least two periods: a slow loop (the schema allows 100 ms) must
        // not be silent every cycle by the clock alone.
        c->set_feedback_timeout_ns(
            std::max(std::int64_t{vehicle.rt.feedback_timeout_ms} * 1'000'000, 2 * vehicle.rt.period_ns));
      can = c.get();
      bus = std::move(c);
    }
  } catch (const Error& e) {
    std::cerr << "tandem-rt: " << vehicle.name << ": " << e.what() << "\n";
    return rt_exit::exit_code(e);
  }
  robot::ControlLoop loop(vehicle, *bus, *controller, *telemetry, *gains, *tele_shm);
  if (opt.clock == "plant") loop.set_clock_source(robot::ClockSource::kPlant);
  // On the real-time clock the team clock is CLOCK_REALTIME (a team task
  // may come over LCM whenever no scene runs).
  if (opt.clock == "realtime" && !scene) loop.set_epoch_clock(true);
  loop.set_stop_when_done(opt.exit_when_done);

  // Signals are handled by sigtimedwait in this thread only; the RT thread
  // inherits the blocked mask and is never interrupted.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  sigaddset(&set, SIGQUIT);
  ::pthread_sigmask(SIG_BLOCK, &set, nullptr);

  // --check-rt also counts the RT section's system calls; the supervisor is
  // a normal thread started here (signals blocked, default scheduling).
  rt::SyscallMonitor syscall_monitor;
  if (opt.check_rt) {
    syscall_monitor.start_supervisor();
    loop.set_syscall_monitor(&syscall_monitor);
  }

  RunFacts facts;
  facts.vehicle = vehicle.name;
  rt::RtThread thread;
  const double seconds = opt.check_rt && opt.seconds <= 0 ? 10.0 : opt.seconds;
  if (can != nullptr) {
    try {
      can->start(static_cast<std::uint32_t>(
          vehicle.rt.period_ns / 1000));  // NMT start; the drives' heartbeat watchdogs run from here
    } catch (const Error& e) {
      std::cerr << "tandem-rt: " << e.what() << "\n";
      return rt_exit::exit_code(e);
    }
  }
  const std::int64_t t0 = rt::monotonic_ns();  // before start: the loop's whole life is inside [t0, t1]
  try {
    facts.rights = thread.start(rt_setup(vehicle.rt), &robot::ControlLoop::run_thunk, &loop);
  } catch (const rt::RightsError& e) {
    std::cerr << "tandem-rt: " << e.what() << "\n"
              << "tandem-rt: refusing to run vehicle " << vehicle.name
              << " (set rt.rights = \"best_effort\" or pass --rights best_effort to run anyway)\n";
    return rt_exit::kRights;
  }
  std::cout << "tandem-rt " << vehicle.name << ": " << facts.rights.summary() << "\n" << std::flush;
  // A team task over LCM (tandem-team -> tandem-side -> here) when none was
  // given, on the team clock: the plant's time (cycles × period) or CLOCK_REALTIME.
  std::optional<robot::TeamInbox> inbox;
  if (wbc != nullptr && !team && !scene) {
    const double period_s = static_cast<double>(vehicle.rt.period_ns) * 1e-9;
    const bool plant = opt.clock == "plant";
    inbox.emplace(*gains, *telemetry, member, [telemetry, period_s, plant] {
      if (plant)
        return static_cast<double>(telemetry->status.cycles.load(std::memory_order_relaxed)) * period_s;
      return realtime_s();
    });
  }
  const int sig =
      wait_for_end(loop, seconds, opt.exit_when_done ? wbc : nullptr, inbox ? &*inbox : nullptr, wbc);
  if (sig != 0) std::cout << "tandem-rt: " << ::strsignal(sig) << ": driving to the safe state\n";
  loop.request_stop();
  thread.join();
  facts.seconds = static_cast<double>(rt::monotonic_ns() - t0) * 1e-9;

  std::cout << timing_summary(facts, *telemetry, loop) << std::flush;
  if (loop.gains_refused() != 0)
    std::cout << "tandem-rt: " << loop.gains_refused()
              << " gain set(s) in the mailbox refused by the RT thread (a value outside the gains table's "
                 "range, NaN or inf); the running gains were kept\n";
  if (!opt.timing_json.empty()) std::ofstream(opt.timing_json) << timing_json(facts, *telemetry, loop);

  if (wbc != nullptr) {
    const nlohmann::json task = robot::task_json(scene  ? scene->name
                                                 : team ? team->name
                                                        : std::string("hold"),
                                                 *wbc, can->stats());
    std::cout << robot::task_summary(task) << std::flush;
    if (!opt.task_json.empty()) std::ofstream(opt.task_json) << task.dump(2) << "\n";
  }

  int code = rt_exit::kOk;
  const double period_ms = static_cast<double>(vehicle.rt.period_ns) * 1e-6;
  const double safe_ms = static_cast<double>(loop.safe_stop_cycles()) * period_ms;
  const bool confirmed = loop.safe_end() == robot::SafeEnd::kConfirmed;
  if (confirmed) {
    std::cout << "tandem-rt: safe state reached: every drive's own feedback says disabled, " << safe_ms
              << " ms after the stop began\n";
  } else {
    // Not confirmed: the nodes got an NMT stop (their abort-connection
    // reaction, 0x6007, disables them), which is a fault whatever the stop's cause.
    std::cerr
        << "tandem-rt: safe stop NOT confirmed within "
        << static_cast<double>(robot::ControlLoop::kSafeConfirmTimeout_ns) * 1e-6 << " ms: "
        << (can != nullptr && !can->stats().not_disabled.empty()
                ? "still not disabled: " + can->stats().not_disabled
                : std::string("not every drive said disabled"))
        << "; NMT stop sent to every node (their 0x6007 reaction must disable them: check the drives)\n";
    code = rt_exit::kFault;
  }
  if (loop.end() == robot::LoopEnd::kFault) {
    const std::uint32_t bits = telemetry->status.fault_bits.load();
    std::cerr << "tandem-rt: stopped on fault bits 0x" << std::hex << bits << std::dec << " ("
              << fault_names(bits) << ")\n";
    if (can != nullptr && !can->stats().silent_node.empty())
      std::cerr << "tandem-rt: watchdog: node " << can->stats().silent_node << " stopped answering\n";
    if (can != nullptr && !can->stats().dropped_node.empty())
      std::cerr << "tandem-rt: drive " << can->stats().dropped_node
                << " left operation-enabled without a fault (quick stop, STO or a local disable)\n";
    code = rt_exit::kFault;
  }
  if (opt.check_rt) {
    const rt::GuardCounts g = loop.rt_counts();
    const bool ok = g.allocations == 0 && g.locks == 0;
    std::cout << "check-rt: " << (ok ? "OK" : "FAILED") << ": " << g.allocations << " allocations, "
              << g.locks << " locks in the RT section after start\n";
    if (!ok) code = rt_exit::kCheckRtFailed;
    const std::int64_t calls = loop.rt_syscalls();
    if (calls < 0) {
      std::cout << "check-rt: WARNING: system calls not counted: " << loop.syscall_monitor_error() << "\n";
    } else {
      std::cout << "check-rt: " << (calls == 0 ? "OK" : "FAILED") << ": " << calls
                << " system calls in the RT section besides clock_nanosleep, clock_gettime and the CAN I/O\n";
      if (calls != 0) code = rt_exit::kCheckRtFailed;
    }
  }
  return code;
}

}  // namespace
}  // namespace tandem::apps

int main(int argc, char** argv) {
  using tandem::apps::Options;
  Options opt;
  CLI::App app{"tandem-rt: the real-time controller of one vehicle"};
  app.add_option("--vehicle", opt.vehicle, "vehicle file")->capture_default_str();
  app.add_option("--name", opt.name,
                 "run the vehicle under this name (own shared memory and simulated buses sim:<name>_<bus>; "
                 "tandem-sim and tandem-side take the same option)");
  app.add_option("--seconds", opt.seconds,
                 "run this long, then stop (0 = until SIGINT/SIGTERM; --check-rt: 10)");
  app.add_flag("--check-rt", opt.check_rt,
               "fail (exit 6) if the RT section allocates, locks or makes system calls other than the sleep "
               "and CAN I/O");
  app.add_option("--rights", opt.rights, "override rt.rights")
      ->check(CLI::IsMember({"enforce", "best_effort"}));
  app.add_option("--core", opt.core, "override rt.core")->check(CLI::Range(0, 1023));
  app.add_option("--priority", opt.priority, "override rt.priority")->check(CLI::Range(1, 99));
  app.add_option("--overrun-limit", opt.overrun_limit,
                 "override rt.overrun_limit (tests and demos on a shared machine, where a VM stall is not a "
                 "controller fault)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--timing-json", opt.timing_json, "write the timing summary as JSON to this file");
  app.add_option("--io", opt.io,
                 "can: the vehicle file's buses (SocketCAN or tandem-sim) with the whole-body controller; "
                 "null: no drives, zero torque (executive bring-up)")
      ->check(CLI::IsMember({"can", "null"}))
      ->capture_default_str();
  app.add_option("--scene", opt.scene, "task to run (config/scenes/*.toml); default: hold the start pose");
  app.add_option("--team", opt.team,
                 "this vehicle's part of a team task (config/teams/*.toml); without it, a team task may come "
                 "from tandem-team over LCM");
  app.add_option("--team-start", opt.team_start_s,
                 "with --team: the common start on the team clock, s (real-time clock: CLOCK_REALTIME since "
                 "the epoch, required, the same for every vehicle; plant clock: default the file's "
                 "start_delay_s)");
  app.add_option("--clock", opt.clock,
                 "realtime: the periodic 1 kHz clock; plant: simulation only, each cycle starts when the "
                 "lock-step plant's feedback has arrived (deterministic, as fast as the plant allows)")
      ->check(CLI::IsMember({"realtime", "plant"}))
      ->capture_default_str();
  app.add_flag("--exit-when-done", opt.exit_when_done,
               "stop (safe state, exit 0) when the scene's task has ended");
  app.add_option("--task-json", opt.task_json,
                 "write the task summary (errors, force, sigma_w, CAN) as JSON");
  app.add_option(
         "--validate", opt.validate,
         "check VEHICLE_FILE, its robot type and URDF, the --scene/--team file, the bus-load proof, the "
         "CAN interfaces (present, up, bitrates) and the host, move nothing, and exit (0: fit to start, "
         "9: one line per problem)")
      ->option_text("VEHICLE_FILE");
  app.add_flag("--print-schema", opt.print_schema, "print the vehicle-file schema (Markdown) and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : tandem::apps::rt_exit::kUsage;
  }
  if (opt.print_schema) {
    std::cout << tandem::vehicle::vehicle_schema::markdown();
    return 0;
  }
  try {
    if (!opt.validate.empty()) return tandem::apps::validate(opt);
    return tandem::apps::run(opt);
  } catch (const std::exception& e) {
    std::cerr << "tandem-rt: " << e.what() << "\n";
    return tandem::apps::rt_exit::exit_code(e);
  }
}
