#include "sim/team/team_truth.hpp"

#include <algorithm>
#include <cmath>

#include "control/orientation_error.hpp"
#include "team/team_trajectory.hpp"

namespace tandem::sim {
namespace {
constexpr std::uint64_t kPathDecimation = 10;  ///< paths every 10 steps (10 ms at 1 kHz)
}  // namespace

double TeamReport::rms_pos_m() const noexcept {
  return samples ? std::sqrt(sum_pos2_m2 / static_cast<double>(samples)) : 0.0;
}
double TeamReport::rms_ang_rad() const noexcept {
  return samples ? std::sqrt(sum_ang2_rad2 / static_cast<double>(samples)) : 0.0;
}
double TeamReport::rms_tension_err_N() const noexcept {
  return samples ? std::sqrt(sum_tension_err2_N2 / static_cast<double>(samples)) : 0.0;
}
double TeamReport::rms_int_err(std::size_t k) const noexcept {
  return samples && k < sum_int_err2.size() ? std::sqrt(sum_int_err2[k] / static_cast<double>(samples)) : 0.0;
}

TeamTruth::TeamTruth(const team::TeamFile& team, TeamPlant& plant, const Eigen::Vector3d& object_start_m)
    : team_(team), plant_(plant), start_s_(team.start_delay_s) {
  report_.object_start_m = object_start_m;
  for (int k = 0; k < team.linkage->internal_size(); ++k)
    report_.internal_names.emplace_back(team.linkage->internal_name(k));
  report_.sum_int_err2.assign(report_.internal_names.size(), 0.0);
  report_.max_int_err.assign(report_.internal_names.size(), 0.0);
  report_.bases.resize(static_cast<std::size_t>(plant.members()));
}

void TeamTruth::set_start(double start_clock_s) noexcept {
  start_s_ = start_clock_s;
  trajectory_.reset();
}

void TeamTruth::measure(double sim_time_s, double team_clock_s, bool all_up, std::size_t enabled,
                        std::size_t drives) {
  TeamReport& r = report_;
  ++r.steps;
  r.sim_time_s = sim_time_s;
  const Eigen::Isometry3d T_o = plant_.T_world_object();
  if (all_up && r.first_enabled_s < 0.0) r.first_enabled_s = r.sim_time_s;
  // The vehicles take the object's start pose from their grasps when they
  // switch to the grasp law (robot::TeamTask::switch_s) and hold it until
  // the start: the reference is anchored where the object is at the start.
  const bool anchor_now = r.first_enabled_s >= 0.0 && team_clock_s >= start_s_;
  if (anchor_now && !trajectory_) {
    trajectory_.emplace(team::object_trajectory(team_, control::Pose{T_o.linear(), T_o.translation()}));
  }
  if (r.first_enabled_s >= 0.0 && r.all_disabled_s < 0.0 && enabled < drives && r.safe_stop_seen_s < 0.0) {
    r.safe_stop_seen_s = r.sim_time_s;
    r.object_at_stop_m = T_o.translation();
    r.object_speed_at_stop_m_s = plant_.object_twist().tail<3>().norm();
  }
  if (r.first_enabled_s >= 0.0 && r.all_disabled_s < 0.0 && enabled == 0) r.all_disabled_s = r.sim_time_s;

  const TeamPlant::Vec6 twist = plant_.object_twist();
  r.max_object_speed_m_s = std::max(r.max_object_speed_m_s, twist.tail<3>().norm());
  r.max_object_rate_rad_s = std::max(r.max_object_rate_rad_s, twist.head<3>().norm());
  const int n = plant_.members();
  cooperation::VecStack w(6 * n);
  for (int k = 0; k < n; ++k) {
    w.segment<6>(6 * k) = plant_.grasp_wrench_world(k);
    r.max_grasp_force_N = std::max(r.max_grasp_force_N, w.segment<3>(6 * k + 3).norm());
  }
  if (r.safe_stop_seen_s >= 0.0) {
    r.max_object_speed_after_stop_m_s = std::max(r.max_object_speed_after_stop_m_s, twist.tail<3>().norm());
    r.object_travel_after_stop_m =
        std::max(r.object_travel_after_stop_m, (T_o.translation() - r.object_at_stop_m).norm());
    for (int k = 0; k < n; ++k)
      r.max_grasp_force_after_stop_N =
          std::max(r.max_grasp_force_after_stop_N, w.segment<3>(6 * k + 3).norm());
  }
  cooperation::Vec6 w_res;
  cooperation::VecInternal w_int;
  team_.linkage->decompose(T_o.linear(), w, w_res, w_int);
  if (r.steps % kPathDecimation == 0) {
    r.object_path_m.push_back(T_o.translation());
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd q = plant_.q(k);
      r.bases[static_cast<std::size_t>(k)].emplace_back(q(0), q(1), q(2));
    }
    std::vector<double> row{r.sim_time_s};
    for (Eigen::Index k = 0; k < w_int.size(); ++k) row.push_back(w_int(k));
    r.internal_path.push_back(std::move(row));
    std::vector<double> g{sim_time_s};
    for (Eigen::Index k = 0; k < w.size(); ++k) g.push_back(w(k));
    r.grasp_path.push_back(std::move(g));
  }
  if (!trajectory_) return;
  r.start_clock_s = start_s_;
  const double tau = team_clock_s - start_s_;
  const control::TaskReference ref = trajectory_->evaluate(std::max(0.0, tau));
  if (tau < team_.hold_start_s || tau > trajectory_->duration_s()) return;
  // The last sample of the window: the end of the final hold, before the safe stop.
  r.end_pos_err_m = (T_o.translation() - trajectory_->end_pose().p_world).norm();
  r.end_speed_m_s = twist.tail<3>().norm();
  const double e_p = (T_o.translation() - ref.pose.p_world).norm();
  const double e_a = control::orientation_error(ref.pose.R_world, T_o.linear()).norm();
  ++r.samples;
  r.sum_pos2_m2 += e_p * e_p;
  r.max_pos_m = std::max(r.max_pos_m, e_p);
  r.sum_ang2_rad2 += e_a * e_a;
  r.max_ang_rad = std::max(r.max_ang_rad, e_a);
  const int tensions = n == 2 ? 1 : 3;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < w_int.size(); ++k) {
    const double e = std::abs(w_int(k) - team_.w_int_d(k));
    r.sum_int_err2[static_cast<std::size_t>(k)] += e * e;
    r.max_int_err[static_cast<std::size_t>(k)] = std::max(r.max_int_err[static_cast<std::size_t>(k)], e);
    if (k < tensions) worst = std::max(worst, e);
  }
  r.sum_tension_err2_N2 += worst * worst;
  r.max_tension_err_N = std::max(r.max_tension_err_N, worst);
}

}  // namespace tandem::sim
