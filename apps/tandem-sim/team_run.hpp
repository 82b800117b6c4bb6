#pragma once
// tandem-sim --team: the team's world behind every member's buses, its
// summary and its JSON report (sim::TeamSim does the work).
#include <nlohmann/json.hpp>
#include <string>

#include "sim/vehicle/sim_vehicle.hpp"

namespace tandem::apps {

struct TeamRunOptions {
  std::string team_file;
  std::string vehicles_dir = "config/vehicles";
  std::string silence;  ///< VEHICLE/NODE@SECONDS, or empty
  std::string report_json;
  std::string ready_file;
  double idle_s = 2.0;
  bool fast_wire = true;
  /// Every member runs as <vehicle><suffix> (its shared memory and buses; tandem-rt --name the same).
  std::string name_suffix;
  /// "": the vehicles behind their buses (one tandem-rt each); "decentralized"
  /// or "centralized": the whole team in this process (sim::run_in_process).
  std::string in_process;
  double object_mass_scale = 1.0;  ///< the plant's object against the team file's model
  std::string start_file;          ///< the common start, when tandem-team sends the task
  /// The controllers' team clock is CLOCK_REALTIME (tandem-rt on its
  /// real-time clock), not the plant's time.
  bool realtime_team_clock = false;
};

/// The plant loop's gaps into a report (one vehicle's or a team's).
void put_loop_gaps(const sim::LoopGaps& g, nlohmann::json& j);
/// j["buses"]: each bus's timing on its clock and its SYNCs and answers.
void put_bus_timing(const std::vector<sim::BusTiming>& buses, nlohmann::json& j);

/// Runs until SIGINT/SIGTERM or idle; returns the exit code (0 ok, 2 usage, 3 configuration).
int run_team(const TeamRunOptions& options, const volatile bool& stop);

}  // namespace tandem::apps
