#include "sim/team/in_process.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "cooperation/centralized_law.hpp"
#include "ipc/shm_layout.hpp"
#include "robot/wbc_controller.hpp"
#include "sim/team/team_world.hpp"
#include "team/team_trajectory.hpp"

namespace tandem::sim {
namespace {

void fill_state(TeamPlant& plant, int k, double clock_s, robot::RobotState& s) {
  const Eigen::VectorXd q = plant.q(k), qd = plant.qd(k);
  const TeamPlant::Vec6 w = plant.sensor_wrench(k);
  s.n_joints = static_cast<std::uint32_t>(q.size());
  s.clock_s = clock_s;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    s.q_rad[static_cast<std::size_t>(i)] = q(i);
    s.dq_rad_s[static_cast<std::size_t>(i)] = qd(i);
  }
  for (std::size_t i = 0; i < 6; ++i) s.wrench_sensor_N_Nm[i] = w(static_cast<Eigen::Index>(i));
  s.wrench_valid = true;
  s.ready = true;
}

/// What ControlLoop does to a command before it goes out: finite, clamped.
bool finish(const vehicle::VehicleConfig& v, robot::Command& c) {
  for (std::size_t i = 0; i < v.n_joints; ++i)
    if (!std::isfinite(c.tau_Nm[i])) return false;
  for (std::size_t i = 0; i < v.n_joints; ++i)
    c.tau_Nm[i] = std::clamp(c.tau_Nm[i], -v.limits.tau_max[i], v.limits.tau_max[i]);
  return true;
}

}  // namespace

InProcessReport run_in_process(const team::TeamFile& team,
                               const std::vector<const vehicle::VehicleConfig*>& vehicles, TeamLaw law,
                               double object_mass_scale) {
  const auto t_wall = std::chrono::steady_clock::now();
  Eigen::Isometry3d T_W_O;
  std::unique_ptr<TeamPlant> plant = make_team_world(team, vehicles, T_W_O, object_mass_scale);
  TeamTruth truth(team, *plant, T_W_O.translation());
  const std::size_t n = vehicles.size();
  std::vector<std::unique_ptr<robot::WbcController>> ctl;
  std::vector<cooperation::Mat3> R_O_G;
  for (std::size_t k = 0; k < n; ++k) {
    ctl.push_back(std::make_unique<robot::WbcController>(*vehicles[k], team, team.grasps[k].vehicle));
    R_O_G.push_back(team.grasps[k].frame.R_O_G);
  }
  const cooperation::CentralizedLaw central(*team.linkage, *team.object, R_O_G, team.gains);
  const double dt = static_cast<double>(vehicles.front()->rt.period_ns) * 1e-9;
  const double end_s = team.start_delay_s + team::object_trajectory(team, control::Pose{}).duration_s();
  std::vector<robot::RobotState> state(n);
  std::vector<robot::Command> cmd(n);
  std::vector<cooperation::GraspInput> in(n);
  cooperation::CentralizedOutput out;
  InProcessReport r;
  const auto steps = static_cast<std::uint64_t>(std::ceil(end_s / dt));
  for (std::uint64_t c = 0; c < steps; ++c) {
    const double clock_s = static_cast<double>(c) * dt;
    for (std::size_t k = 0; k < n; ++k) fill_state(*plant, static_cast<int>(k), clock_s, state[k]);
    for (std::size_t k = 0; k < n; ++k) r.fault_bits |= ctl[k]->prepare(state[k]);
    if (law == TeamLaw::kDecentralized) {
      for (std::size_t k = 0; k < n; ++k) cmd[k] = ctl[k]->update(state[k], dt);
    } else {
      for (std::size_t k = 0; k < n; ++k) r.fault_bits |= ctl[k]->team_sense(state[k], in[k]);
      central.update(ctl.front()->team_target(), in, out);
      for (std::size_t k = 0; k < n; ++k) cmd[k] = ctl[k]->team_apply(state[k], out.F[k]);
    }
    for (std::size_t k = 0; k < n; ++k) {
      r.fault_bits |= cmd[k].fault_bits;
      if (!finish(*vehicles[k], cmd[k])) r.fault_bits |= shm::kFaultTorque;
    }
    if (r.fault_bits != 0) {
      r.faulted = true;
      break;
    }
    // The command of the state at clock_s acts over the following step, as
    // behind the lock-step simulated buses (tandem-sim --team).
    for (std::size_t k = 0; k < n; ++k) {
      const auto nj = static_cast<Eigen::Index>(vehicles[k]->n_joints);
      plant->set_torque(static_cast<int>(k), Eigen::Map<const Eigen::VectorXd>(cmd[k].tau_Nm.data(), nj));
    }
    plant->step(dt);
    truth.measure(plant->time_s(), plant->time_s(), true, n, n);
  }
  r.truth = truth.report();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall).count();
  return r;
}

}  // namespace tandem::sim
