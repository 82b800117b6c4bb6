#pragma once
// A team in one process (issue 15's baseline, THEORY.md 7.5 and 7.6): the
// world of make_team_world, each vehicle's own controller
// (robot::WbcController, the one tandem-rt runs) fed from MuJoCo directly,
// without buses, the measurement one cycle old as behind the CAN bus.
// kDecentralized: every controller runs its own grasp law, as over CAN.
// kCentralized: one law (cooperation::CentralizedLaw) sees every vehicle's
// quantities and hands each its grasp wrench; each vehicle keeps its own
// vehicle/arm coordination. The ground truth is TeamTruth's, as over CAN.
#include <vector>

#include "sim/team/team_truth.hpp"
#include "team/team_file.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::sim {

enum class TeamLaw { kDecentralized, kCentralized };

struct InProcessReport {
  TeamReport truth;
  double wall_s = 0.0;   ///< how long the run took
  bool faulted = false;  ///< a controller raised a fault (it then ran its safe command)
  std::uint32_t fault_bits = 0;
};

/// Runs the team file's whole motion (start_delay_s, then the trajectory).
/// @throws as make_team_world and robot::WbcController.
[[nodiscard]] InProcessReport run_in_process(const team::TeamFile& team,
                                             const std::vector<const vehicle::VehicleConfig*>& vehicles,
                                             TeamLaw law, double object_mass_scale = 1.0);

}  // namespace tandem::sim
