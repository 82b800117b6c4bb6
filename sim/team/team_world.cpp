#include "sim/team/team_world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "schema/config_error.hpp"

namespace tandem::sim {
namespace {

constexpr double kRad2Deg = 180.0 / std::numbers::pi;
/// The grasp frame must be level with the tool within this (m) and tilted like it within this (rad).
constexpr double kHeightTolerance_m = 1e-3;
constexpr double kTiltTolerance_rad = 1e-3;

Eigen::Matrix3d yaw(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TeamSceneSpec team_spec(const team::TeamFile& team,
                        const std::vector<const vehicle::VehicleConfig*>& vehicles, double mass_scale) {
  TeamSceneSpec s;
  s.name = team.name;
  for (const vehicle::VehicleConfig* v : vehicles) {
    TeamMember m;
    m.name = v->name;
    m.urdf = v->robot.urdf_path;
    m.armature.assign(v->robot.armature_kg_m2.begin(), v->robot.armature_kg_m2.end());
    s.members.push_back(std::move(m));
  }
  s.object.mass_kg = team.object->mass() * mass_scale;
  s.object.com_m = team.object->com();
  s.object.inertia_com_kg_m2 = team.object->inertia_com() * mass_scale;
  return s;
}

}  // namespace

std::unique_ptr<TeamPlant> make_team_world(const team::TeamFile& team,
                                           const std::vector<const vehicle::VehicleConfig*>& vehicles,
                                           Eigen::Isometry3d& T_W_O, double object_mass_scale) {
  if (!(object_mass_scale > 0.0 && object_mass_scale <= 10.0))
    throw schema::ConfigError("object mass scale " + std::to_string(object_mass_scale) +
                              " (allowed: (0, 10])");
  if (vehicles.empty() || vehicles.size() != team.grasps.size())
    throw schema::ConfigError(team.file + ": grasps: " + std::to_string(team.grasps.size()) + " grasps, " +
                              std::to_string(vehicles.size()) + " vehicles given");
  auto plant = std::make_unique<TeamPlant>(team_spec(team, vehicles, object_mass_scale));

  // The tool of each vehicle at its nominal posture, base at the origin.
  std::vector<Eigen::Isometry3d> T_tool0;
  std::vector<std::vector<double>> q_nom;
  T_tool0.reserve(vehicles.size());
  q_nom.reserve(vehicles.size());
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const vehicle::VehicleConfig& v = *vehicles[k];
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(
        v.robot.q_nominal.data(), static_cast<Eigen::Index>(v.robot.q_nominal.size()));
    if (q.size() != plant->dof(static_cast<int>(k)))
      throw schema::ConfigError(v.file + ": robot.q_nominal: " + std::to_string(q.size()) +
                                " values, MuJoCo sees " + std::to_string(plant->dof(static_cast<int>(k))) +
                                " joints in " + v.robot.urdf_path);
    q.head<3>().setZero();
    plant->set_state(static_cast<int>(k), q, Eigen::VectorXd::Zero(q.size()));
    T_tool0.push_back(plant->T_world_tool(static_cast<int>(k)));
    q_nom.push_back(v.robot.q_nominal);
  }
  // The object level at yaw 0, centred at the origin, at the height of grasp 0's tool.
  T_W_O = Eigen::Isometry3d::Identity();
  const team::TeamGrasp& g0 = team.grasps.front();
  const double z0 = T_tool0.empty() ? 0.0 : T_tool0[0].translation().z();
  T_W_O.translation() = Eigen::Vector3d(0.0, 0.0, z0 - g0.frame.r_O_m.z());
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const team::TeamGrasp& g = team.grasps[k];
    const std::string who = team.file + ": grasps[" + std::to_string(k) + "] (" + g.vehicle + ")";
    const Eigen::Matrix3d R_W_G = T_W_O.linear() * g.frame.R_O_G;
    const Eigen::Matrix3d M = R_W_G * T_tool0[k].linear().transpose();  // must be a turn about z
    const double tilt = std::acos(std::clamp(M(2, 2), -1.0, 1.0));
    if (tilt > kTiltTolerance_rad)
      throw schema::ConfigError(
          who + ": rpy_deg: the grasp frame is tilted " + std::to_string(tilt * kRad2Deg) +
          " deg from the tool of " + vehicles[k]->file +
          " at its nominal posture (allowed: a turn about the vertical; tandem-sim starts "
          "each vehicle at its nominal posture)");
    const double psi = std::atan2(M(1, 0), M(0, 0));
    const Eigen::Vector3d p_G = T_W_O * g.frame.r_O_m;
    const Eigen::Vector3d base = p_G - yaw(psi) * T_tool0[k].translation();
    if (std::abs(base.z()) > kHeightTolerance_m)
      throw schema::ConfigError(
          who + ": point_m: the grasp is " + std::to_string(base.z() * 1e3) + " mm above the tool of " +
          vehicles[k]->file +
          " at its nominal posture (allowed: level with grasp 0 within 1 mm; tandem-sim "
          "starts each vehicle at its nominal posture)");
    std::vector<double> q = q_nom[k];  // at least 3 entries: the sizes matched above
    q[0] = base.x();
    q[1] = base.y();
    q[2] = psi;
    const auto n = static_cast<Eigen::Index>(q.size());
    plant->set_state(static_cast<int>(k), Eigen::Map<const Eigen::VectorXd>(q.data(), n),
                     Eigen::VectorXd::Zero(n));
  }
  plant->set_object_pose(T_W_O);
  plant->grasp();
  return plant;
}

}  // namespace tandem::sim
