// tandem-sim: the simulated vehicle (MuJoCo plant + CiA 402 drives, base
// drive and F/T sensor) on the simulated CAN buses of a vehicle file, so
// tandem-rt drives it exactly as it drives the real one (docs/sim.md).
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "apps/tandem-sim/team_run.hpp"
#include "rt/rt_thread.hpp"
#include "scene/scene_file.hpp"
#include "scene/task_error_json.hpp"
#include "schema/config_error.hpp"
#include "sim/mujoco_model.hpp"
#include "sim/vehicle/sim_vehicle.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
volatile bool g_stop = false;
void on_signal(int) {
  g_stop = true;
}

}  // namespace

namespace {

/// The plant loop is the main thread: the same process and thread setup as
/// tandem-rt's control thread, best effort (a simulator without the rights
/// still runs, and says what it lacks). Nothing when neither is asked for.
void setup_plant_loop(int core, int rt_priority, tandem::rt::ProcessRt& process_rt) {
  if (core < 0 && rt_priority <= 0) return;
  tandem::rt::RtSetup rt_setup;
  rt_setup.core = core;
  rt_setup.priority = rt_priority;
  rt_setup.lock_memory = rt_priority > 0;  // with SCHED_FIFO a page fault would stall the drives
  tandem::rt::RtReport rt_report;
  process_rt.apply(rt_setup, rt_report);
  tandem::rt::configure_current_thread(rt_setup, rt_report);
  std::printf("tandem-sim: plant loop: %s\n", rt_report.summary().c_str());
  if (!rt_report.complete())
    std::fprintf(stderr,
                 "tandem-sim: WARNING: real-time setup incomplete: the simulated drives may answer late "
                 "under load and trip tandem-rt's feedback watchdog\n");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tandem;
  std::string vehicle_path = "config/vehicles/romeo.toml";
  std::string name;
  std::string scene_path = "config/scenes/whiteboard.toml";
  std::string clock = "lockstep";
  std::string silence;
  std::string drive_event;
  std::string report_json;
  std::string ready_file;
  double idle_s = 2.0;
  CLI::App app{"tandem-sim: a simulated vehicle on the simulated CAN bus"};
  app.add_option("--vehicle", vehicle_path, "vehicle file")->capture_default_str();
  app.add_option("--name", name,
                 "serve the vehicle under this name (tandem-rt --name: buses sim:<name>_<bus>)");
  app.add_option("--scene", scene_path, "scene file (config/scenes/)")->capture_default_str();
  app.add_option("--clock", clock, "lockstep: one plant step per SYNC; realtime: own 1 kHz wall clock")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  app.add_option("--silence", silence,
                 "NODE@SECONDS: the node stops answering at that simulated time (tests)");
  app.add_option("--drive-event", drive_event,
                 "NODE@SECONDS:EVENT: at that simulated time the drive does EVENT on its own: quick-stop, "
                 "sto (safe torque off, no fault) or ignore-disable (its CiA 402 layer ignores disabling "
                 "controlwords; NMT and its watchdog still act) (tests)");
  app.add_option("--idle-exit", idle_s, "exit this long after the last SYNC (once one was seen)")
      ->capture_default_str();
  app.add_option("--report-json", report_json, "write the ground-truth report as JSON");
  app.add_option("--ready-file", ready_file, "touch this file once the buses exist (for scripts)");
  bool print_schema = false;
  int rt_priority = 0;
  int core = -1;
  app.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority for the plant loop (0: normal scheduling); below tandem-rt's, so the "
                 "controller still wins, but above builds and tests that would starve the simulated drives")
      ->check(CLI::Range(0, 98));
  app.add_option("--core", core, "pin the plant loop to this CPU (-1: any)");
  app.add_flag("--print-schema", print_schema, "print the scene-file schema (Markdown) and exit");
  tandem::apps::TeamRunOptions team;
  app.add_option(
      "--team", team.team_file,
      "serve a team instead (config/teams/*.toml): every vehicle of the file and the object in one "
      "world, each vehicle on its own buses (lock-step clock; --silence VEHICLE/NODE@SECONDS)");
  app.add_option("--vehicles-dir", team.vehicles_dir, "with --team: where <vehicle>.toml are")
      ->capture_default_str();
  app.add_option(
      "--name-suffix", team.name_suffix,
      "with --team: serve every vehicle as <vehicle><suffix> (tandem-rt --name <vehicle><suffix>)");
  app.add_option("--in-process", team.in_process,
                 "with --team: run the whole team in this process instead, no buses (decentralized: each "
                 "vehicle's own controller and grasp law; centralized: the baseline of THEORY.md 7.5)")
      ->check(CLI::IsMember({"decentralized", "centralized"}));
  app.add_option(
         "--object-mass-scale", team.object_mass_scale,
         "with --team: the plant's object is this much heavier (mass and inertia) than the team file's "
         "model, which the controllers keep (robustness)")
      ->check(CLI::Range(0.1, 10.0))
      ->capture_default_str();
  app.add_option("--team-start-file", team.start_file,
                 "with --team, when tandem-team sends the task: read its common start (s on the team clock) "
                 "from this file once it appears, for the ground truth's reference");
  std::string team_clock = "plant";
  app.add_option("--team-clock", team_clock,
                 "with --team: the controllers' team clock, for the ground truth: plant (tandem-rt --clock "
                 "plant) or realtime (tandem-rt on its real-time clock: CLOCK_REALTIME; use --wire wall)")
      ->check(CLI::IsMember({"plant", "realtime"}))
      ->capture_default_str();
  std::string wire = "fast";
  app.add_option(
         "--wire", wire,
         "with --team: fast: frames cross the buses at once (for tandem-rt --clock plant); wall: each "
         "frame takes its bit time")
      ->check(CLI::IsMember({"fast", "wall"}))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (print_schema) {
    std::cout << scene::scene_schema::markdown();
    return 0;
  }
  if (!team.team_file.empty()) {
    if (clock != "lockstep") {
      std::cerr << "tandem-sim: --team runs on the lock-step clock only\n";
      return 2;
    }
    team.silence = silence;
    team.fast_wire = wire == "fast";
    team.realtime_team_clock = team_clock == "realtime";
    team.report_json = report_json;
    team.ready_file = ready_file;
    team.idle_s = idle_s;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    tandem::rt::ProcessRt process_rt;  // kept for the whole run
    setup_plant_loop(core, rt_priority, process_rt);
    return tandem::apps::run_team(team, g_stop);
  }
  sim::SimOptions opt;
  opt.clock = clock == "realtime" ? sim::SimClock::kRealTime : sim::SimClock::kLockStep;
  if (!silence.empty()) {
    const auto at = silence.find('@');
    try {
      if (at == std::string::npos) throw std::invalid_argument("no @");
      opt.silence_node = silence.substr(0, at);
      opt.silence_at_s = std::stod(silence.substr(at + 1));
    } catch (const std::exception&) {
      std::cerr << "tandem-sim: --silence: expected NODE@SECONDS, got \"" << silence << "\"\n";
      return 2;
    }
  }
  if (!drive_event.empty()) {
    const auto at = drive_event.find('@');
    const auto colon = drive_event.find(':', at == std::string::npos ? 0 : at);
    bool ok = at != std::string::npos && colon != std::string::npos && at > 0 &&
              sim::parse_drive_event(drive_event.substr(colon + 1), opt.event);
    if (ok) {
      try {
        std::size_t used = 0;
        const std::string t = drive_event.substr(at + 1, colon - at - 1);
        opt.event_at_s = std::stod(t, &used);
        ok = used == t.size() && opt.event_at_s >= 0.0;
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      std::cerr << "tandem-sim: --drive-event: expected NODE@SECONDS:EVENT (SECONDS >= 0; EVENT one of "
                   "quick-stop, sto, ignore-disable), got \""
                << drive_event << "\"\n";
      return 2;
    }
    opt.event_node = drive_event.substr(0, at);
  }
  try {
    vehicle::VehicleConfig vehicle = vehicle::load_vehicle(vehicle_path);
    tandem::drivers::BusLayout layout = vehicle::load_vehicle_can(vehicle);
    if (!name.empty()) vehicle::set_instance_name(vehicle, layout, name);
    const scene::SceneFile scene = scene::load_scene(scene_path);
    if (!opt.silence_node.empty() && layout.node(opt.silence_node) == nullptr) {
      std::cerr << "tandem-sim: --silence: " << vehicle.file << " has no node \"" << opt.silence_node
                << "\"\n";
      return 2;
    }
    if (!opt.event_node.empty()) {
      const drivers::NodeConfig* n = layout.node(opt.event_node);
      if (n == nullptr || n->kind == drivers::NodeKind::kFtSensor) {
        std::cerr << "tandem-sim: --drive-event: " << vehicle.file << " has no drive \"" << opt.event_node
                  << "\"\n";
        return 2;
      }
    }
    sim::SimVehicle sim(vehicle, layout, scene, opt);
    tandem::rt::ProcessRt process_rt;  // kept for the whole run
    setup_plant_loop(core, rt_priority, process_rt);
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    std::printf("tandem-sim %s: scene %s, %s clock, %zu buses served\n", vehicle.name.c_str(),
                scene.name.c_str(), clock.c_str(), layout.buses.size());
    std::fflush(stdout);
    if (!ready_file.empty()) std::ofstream(ready_file) << "ready\n";
    const sim::SimReport r = sim.run(g_stop, idle_s);
    std::printf(
        "tandem-sim %s: %llu steps (%.3f s simulated), %llu SYNC rounds; drives enabled at %.3f s; "
        "base travel %.3f m; contact %llu samples, mean %.2f N, max %.2f N; longest pause of the plant loop "
        "%.1f ms (%.1f ms of it on the CPU; %llu over 10 ms)\n",
        vehicle.name.c_str(), static_cast<unsigned long long>(r.steps), r.sim_time_s,
        static_cast<unsigned long long>(r.syncs), r.first_enabled_s, r.base_travel_m,
        static_cast<unsigned long long>(r.contact_samples),
        r.contact_samples ? r.sum_contact_N / static_cast<double>(r.contact_samples) : 0.0, r.max_contact_N,
        r.gaps.max_loop_gap_ms, r.gaps.max_loop_gap_cpu_ms,
        static_cast<unsigned long long>(r.gaps.loop_gaps_over_10ms));
    const tandem::control::TaskErrorStats& t = r.truth;
    if (t.samples > 0) {
      std::printf(
          "tandem-sim: ground truth over %llu samples: position RMS %.3f mm (max %.3f), orientation RMS %.3f "
          "deg, normal force error RMS %.3f N (max %.3f, mean force %.3f N)\n",
          static_cast<unsigned long long>(t.samples), t.rms_pos_m() * 1e3, t.max_pos_m * 1e3,
          t.rms_ang_rad() * kDeg, t.rms_force_err_N(), t.max_force_err_N, t.mean_force_N());
    }
    for (const tandem::sim::BusTiming& b : r.buses) {
      std::printf(
          "tandem-sim: bus %s on its clock: first frame of a cycle to its SYNC p50 %.1f us, p99 %.1f us, max "
          "%.1f "
          "us; SYNC to SYNC p50 %.1f us, max %.1f us\n",
          b.bus.c_str(), b.command_window.p50_ns / 1e3, b.command_window.p99_ns / 1e3,
          b.command_window.max_ns / 1e3, b.sync_interval.p50_ns / 1e3, b.sync_interval.max_ns / 1e3);
    }
    if (r.silenced_at_s >= 0.0)
      std::printf("tandem-sim: %s silenced at %.3f s; safe stop (drives disabled) seen at %.3f s\n",
                  opt.silence_node.c_str(), r.silenced_at_s, r.safe_stop_seen_s);
    if (!report_json.empty()) {
      nlohmann::json j{
          {"joints", r.joints},
          {"steps", r.steps},
          {"syncs", r.syncs},
          {"sim_time_s", r.sim_time_s},
          {"first_enabled_s", r.first_enabled_s},
          {"silenced_at_s", r.silenced_at_s},
          {"drive_event_s", r.drive_event_s},
          {"safe_stop_seen_s", r.safe_stop_seen_s},
          {"all_disabled_s", r.all_disabled_s},
          {"last_sync_s", r.last_sync_s},
          {"drives", r.drives},
          {"drives_abort_armed", r.drives_abort_armed},
          {"sync_watchdog_s", r.sync_watchdog_s},
          {"sync_watchdog_node", r.sync_watchdog_node},
          {"max_joint_travel_after_stop", r.max_joint_travel_after_stop},
          {"joint_travel_after_stop", r.joint_travel_after_stop},
          {"contact_samples", r.contact_samples},
          {"mean_contact_N",
           r.contact_samples ? r.sum_contact_N / static_cast<double>(r.contact_samples) : 0.0},
          {"max_contact_N", r.max_contact_N},
          {"sliding_samples", r.sliding_samples},
          {"mean_friction_N",
           r.sliding_samples ? r.sum_friction_N / static_cast<double>(r.sliding_samples) : 0.0},
          {"mean_mu_sliding", r.sliding_samples ? r.sum_mu / static_cast<double>(r.sliding_samples) : 0.0},
          {"base_travel_m", r.base_travel_m},
          {"base_final", {{"x_m", r.base_final(0)}, {"y_m", r.base_final(1)}, {"yaw_rad", r.base_final(2)}}},
          {"push_applied_s", r.push_applied_s},
          {"min_abs_q", r.min_abs_q},
          {"max_joint_speed_rad_s", r.max_joint_speed}};
      tandem::apps::put_loop_gaps(r.gaps, j);
      tandem::apps::put_bus_timing(r.buses, j);
      j["truth"] = {{"samples", t.samples}};
      tandem::scene::put_task_errors(t, j["truth"]);
      std::ofstream(report_json) << j.dump(2) << "\n";
    }
    return 0;
  } catch (const schema::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 3;
  } catch (const tandem::sim::SceneError& e) {
    std::cerr << "tandem-sim: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "tandem-sim: " << e.what() << "\n";
    return 1;
  }
}
