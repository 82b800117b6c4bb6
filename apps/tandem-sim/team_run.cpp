#include "apps/tandem-sim/team_run.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "schema/config_error.hpp"
#include "sim/team/in_process.hpp"
#include "sim/team/team_sim.hpp"
#include "team/team_file.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::apps {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

nlohmann::json member_json(const sim::SimReport& r) {
  nlohmann::json j{{"steps", r.steps},
                   {"syncs", r.syncs},
                   {"first_enabled_s", r.first_enabled_s},
                   {"silenced_at_s", r.silenced_at_s},
                   {"safe_stop_seen_s", r.safe_stop_seen_s},
                   {"base_travel_m", r.base_travel_m},
                   {"max_joint_speed_rad_s", r.max_joint_speed}};
  put_bus_timing(r.buses, j);
  return j;
}

nlohmann::json report_json(const sim::TeamReport& r, const std::vector<std::string>& names,
                           const team::TeamFile& team, double mass_scale) {
  nlohmann::json j{{"steps", r.steps},
                   {"sim_time_s", r.sim_time_s},
                   {"first_enabled_s", r.first_enabled_s},
                   {"safe_stop_seen_s", r.safe_stop_seen_s},
                   {"all_disabled_s", r.all_disabled_s},
                   {"samples", r.samples},
                   {"rms_pos_m", r.rms_pos_m()},
                   {"max_pos_m", r.max_pos_m},
                   {"rms_ang_deg", r.rms_ang_rad() * kDeg},
                   {"max_ang_deg", r.max_ang_rad * kDeg},
                   {"rms_tension_err_N", r.rms_tension_err_N()},
                   {"max_tension_err_N", r.max_tension_err_N},
                   {"max_grasp_force_N", r.max_grasp_force_N},
                   {"max_object_speed_m_s", r.max_object_speed_m_s},
                   {"max_object_rate_rad_s", r.max_object_rate_rad_s},
                   {"end_pos_err_m", r.end_pos_err_m},
                   {"start_clock_s", r.start_clock_s},
                   {"max_grasp_force_after_stop_N", r.max_grasp_force_after_stop_N},
                   {"max_object_speed_after_stop_m_s", r.max_object_speed_after_stop_m_s},
                   {"object_travel_after_stop_m", r.object_travel_after_stop_m},
                   {"object_speed_at_stop_m_s", r.object_speed_at_stop_m_s},
                   {"end_speed_m_s", r.end_speed_m_s},
                   {"object_start_m", {r.object_start_m.x(), r.object_start_m.y(), r.object_start_m.z()}}};
  put_loop_gaps(r.gaps, j);
  nlohmann::json internal = nlohmann::json::array();
  for (std::size_t k = 0; k < r.internal_names.size(); ++k)
    internal.push_back(
        {{"name", r.internal_names[k]}, {"rms_err", r.rms_int_err(k)}, {"max_err", r.max_int_err[k]}});
  j["internal"] = internal;
  j["internal_desired"] = std::vector<double>(team.w_int_d.data(), team.w_int_d.data() + team.w_int_d.size());
  j["team"] = team.name;
  j["object_mass_scale"] = mass_scale;
  j["start_delay_s"] = team.start_delay_s;
  nlohmann::json members = nlohmann::json::object();
  for (std::size_t k = 0; k < r.members.size(); ++k) members[names[k]] = member_json(r.members[k]);
  j["members"] = members;
  // Paths every 10 ms, for the plots.
  nlohmann::json obj = nlohmann::json::array();
  for (const Eigen::Vector3d& p : r.object_path_m) obj.push_back({p.x(), p.y(), p.z()});
  j["object_path_m"] = obj;
  nlohmann::json bases = nlohmann::json::object();
  for (std::size_t k = 0; k < r.bases.size(); ++k) {
    nlohmann::json b = nlohmann::json::array();
    for (const Eigen::Vector3d& p : r.bases[k]) b.push_back({p.x(), p.y(), p.z()});
    bases[names[k]] = b;
  }
  j["base_paths"] = bases;
  j["internal_path"] = r.internal_path;
  j["grasp_path"] = r.grasp_path;
  nlohmann::json names_j = nlohmann::json::array();
  for (const std::string& n : names) names_j.push_back(n);
  j["vehicles"] = names_j;
  return j;
}

void print_truth(const sim::TeamReport& r, const std::vector<std::string>& names) {
  if (r.samples > 0) {
    std::printf(
        "tandem-sim team: ground truth over %llu samples: object RMS %.3f mm (max %.3f), %.3f deg (max "
        "%.3f); "
        "worst tension error RMS %.3f N (max %.3f)\n",
        static_cast<unsigned long long>(r.samples), r.rms_pos_m() * 1e3, r.max_pos_m * 1e3,
        r.rms_ang_rad() * kDeg, r.max_ang_rad * kDeg, r.rms_tension_err_N(), r.max_tension_err_N);
  }
  for (std::size_t k = 0; k < r.members.size(); ++k)
    std::printf("tandem-sim team: %s: base travel %.3f m, drives enabled at %.3f s\n", names[k].c_str(),
                r.members[k].base_travel_m, r.members[k].first_enabled_s);
}

}  // namespace

void put_bus_timing(const std::vector<sim::BusTiming>& buses, nlohmann::json& j) {
  const auto us = [](const rt::Percentiles& p) {
    return nlohmann::json{{"count", p.count},         {"p50_us", p.p50_ns / 1e3},
                          {"p99_us", p.p99_ns / 1e3}, {"p999_us", p.p999_ns / 1e3},
                          {"max_us", p.max_ns / 1e3}, {"mean_us", p.mean_ns / 1e3}};
  };
  j["buses"] = nlohmann::json::array();
  for (const sim::BusTiming& b : buses) {
    j["buses"].push_back({{"bus", b.bus},
                          {"command_window", us(b.command_window)},
                          {"sync_interval", us(b.sync_interval)},
                          {"syncs", b.syncs},
                          {"answers", b.answers}});
  }
}

void put_loop_gaps(const sim::LoopGaps& g, nlohmann::json& j) {
  j["max_loop_gap_ms"] = g.max_loop_gap_ms;
  j["max_loop_gap_cpu_ms"] = g.max_loop_gap_cpu_ms;
  j["max_loop_gap_end_s"] = g.max_loop_gap_end_s;
  j["loop_gaps_over_10ms"] = g.loop_gaps_over_10ms;
}

int run_team(const TeamRunOptions& opt, const volatile bool& stop) {
  try {
    // The vehicles this simulator can host: the vehicle files it has.
    std::vector<std::string> known;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(opt.vehicles_dir, ec))
      if (e.path().extension() == ".toml") known.push_back(e.path().stem().string());
    if (known.empty()) {
      std::cerr << "tandem-sim: --vehicles-dir " << opt.vehicles_dir
                << ": no vehicle files (<vehicle>.toml)\n";
      return 2;
    }
    std::sort(known.begin(), known.end());
    const team::TeamFile team = team::load_team(opt.team_file, known);
    std::string silence_vehicle;
    sim::SimOptions silence;
    if (!opt.silence.empty()) {
      const auto slash = opt.silence.find('/');
      const auto at = opt.silence.find('@');
      try {
        if (slash == std::string::npos || at == std::string::npos || at < slash)
          throw std::invalid_argument("");
        silence_vehicle = opt.silence.substr(0, slash);
        silence.silence_node = opt.silence.substr(slash + 1, at - slash - 1);
        silence.silence_at_s = std::stod(opt.silence.substr(at + 1));
      } catch (const std::exception&) {
        std::cerr << "tandem-sim: --silence: expected VEHICLE/NODE@SECONDS with --team, got \"" << opt.silence
                  << "\"\n";
        return 2;
      }
      if (team.grasp_of(silence_vehicle) < 0) {
        std::cerr << "tandem-sim: --silence: " << team.file << " has no vehicle \"" << silence_vehicle
                  << "\"\n";
        return 2;
      }
    }
    std::vector<sim::TeamVehicle> vehicles;
    std::vector<std::string> names;
    for (const team::TeamGrasp& g : team.grasps) {
      sim::TeamVehicle v;
      v.vehicle = vehicle::load_vehicle(opt.vehicles_dir + "/" + g.vehicle + ".toml");
      v.layout = vehicle::load_vehicle_can(v.vehicle);
      if (!opt.name_suffix.empty())
        vehicle::set_instance_name(v.vehicle, v.layout, g.vehicle + opt.name_suffix);
      if (g.vehicle == silence_vehicle) {
        if (v.layout.node(silence.silence_node) == nullptr) {
          std::cerr << "tandem-sim: --silence: " << v.vehicle.file << " has no node \""
                    << silence.silence_node << "\"\n";
          return 2;
        }
        v.options = silence;
      }
      names.push_back(g.vehicle);
      vehicles.push_back(std::move(v));
    }
    if (!opt.in_process.empty()) {
      std::vector<const vehicle::VehicleConfig*> configs;
      for (const sim::TeamVehicle& v : vehicles) configs.push_back(&v.vehicle);
      const sim::TeamLaw law =
          opt.in_process == "centralized" ? sim::TeamLaw::kCentralized : sim::TeamLaw::kDecentralized;
      std::printf("tandem-sim team %s: %zu vehicles in one process, %s law\n", team.name.c_str(),
                  configs.size(), opt.in_process.c_str());
      std::fflush(stdout);
      const sim::InProcessReport ip = sim::run_in_process(team, configs, law, opt.object_mass_scale);
      std::printf("tandem-sim team %s: %llu steps (%.3f s simulated) in %.2f s (%.2fx real time)%s\n",
                  team.name.c_str(), static_cast<unsigned long long>(ip.truth.steps), ip.truth.sim_time_s,
                  ip.wall_s, ip.wall_s > 0 ? ip.truth.sim_time_s / ip.wall_s : 0.0,
                  ip.faulted ? "; stopped on a controller fault" : "");
      print_truth(ip.truth, names);
      if (!opt.report_json.empty()) {
        nlohmann::json j = report_json(ip.truth, names, team, opt.object_mass_scale);
        j["law"] = opt.in_process;
        j["in_process"] = true;
        j["wall_s"] = ip.wall_s;
        j["fault_bits"] = ip.fault_bits;
        std::ofstream(opt.report_json) << j.dump(1) << "\n";
      }
      return ip.faulted ? 1 : 0;
    }
    sim::TeamSim sim(team, std::move(vehicles), opt.fast_wire, opt.object_mass_scale);
    if (!opt.start_file.empty()) sim.watch_start_file(opt.start_file);
    sim.set_realtime_team_clock(opt.realtime_team_clock);
    std::printf("tandem-sim team %s: %zu vehicles in one world, %s, %s wire\n", team.name.c_str(),
                sim.members(),
                opt.realtime_team_clock ? "its own 1 kHz wall clock (team clock CLOCK_REALTIME)"
                                        : "lock-step clock (team clock: the plant's time)",
                opt.fast_wire ? "fast" : "wall-time");
    std::fflush(stdout);
    if (!opt.ready_file.empty()) std::ofstream(opt.ready_file) << "ready\n";
    const sim::TeamReport r = sim.run(stop, opt.idle_s);
    std::printf(
        "tandem-sim team %s: %llu steps (%.3f s simulated); drives enabled at %.3f s; longest pause of the "
        "plant "
        "loop %.1f ms\n",
        team.name.c_str(), static_cast<unsigned long long>(r.steps), r.sim_time_s, r.first_enabled_s,
        r.gaps.max_loop_gap_ms);
    print_truth(r, names);
    if (r.safe_stop_seen_s >= 0.0)
      std::printf(
          "tandem-sim team: a drive left operation-enabled at %.3f s; every drive disabled at %.3f s\n",
          r.safe_stop_seen_s, r.all_disabled_s);
    if (!opt.report_json.empty())
      std::ofstream(opt.report_json) << report_json(r, names, team, opt.object_mass_scale).dump(1) << "\n";
    return 0;
  } catch (const schema::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 3;
  } catch (const sim::SceneError& e) {
    std::cerr << "tandem-sim: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace tandem::apps
