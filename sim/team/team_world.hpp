#pragma once
// A team's MuJoCo world at its start: every vehicle of the team file
// (sim::TeamPlant, each MuJoCo's own import of its URDF) and the object,
// the object level at yaw 0 above the origin at the height of grasp 0's
// tool, every vehicle at its nominal posture turned and placed so that its
// tool is at its grasp, the welds closed. The team file's grasp frames must
// be reachable so: level with the tool, tilted like it.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "sim/team_plant.hpp"
#include "team/team_file.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::sim {

/// `vehicles` in the team file's grasp order; T_W_O: where the object starts.
/// `object_mass_scale`: the plant's object is this much heavier (mass and
/// inertia) than the team file's model, which the controllers keep (the
/// robustness case of a wrong object model).
/// @throws schema::ConfigError naming the grasp that does not fit, SceneError for a URDF MuJoCo refuses.
[[nodiscard]] std::unique_ptr<TeamPlant> make_team_world(
    const team::TeamFile& team, const std::vector<const vehicle::VehicleConfig*>& vehicles,
    Eigen::Isometry3d& T_W_O, double object_mass_scale = 1.0);

}  // namespace tandem::sim
