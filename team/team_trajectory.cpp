#include "team/team_trajectory.hpp"

#include <Eigen/Geometry>

namespace tandem::team {

control::Trajectory object_trajectory(const TeamFile& team, const control::Pose& start) {
  control::Trajectory t(start);
  if (team.hold_start_s > 0.0) t.hold(team.hold_start_s);
  for (const TeamSegment& s : team.segments) {
    control::Pose to = t.end_pose();
    to.p_world += s.dp_m;
    to.R_world = Eigen::AngleAxisd(s.dyaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * to.R_world;
    t.move_to(to, s.duration_s);
    if (s.hold_s > 0.0) t.hold(s.hold_s);
  }
  if (team.final_hold_s > 0.0) t.hold(team.final_hold_s);
  return t;
}

void team_target(const control::Trajectory& trajectory, const TeamFile& team, double t_s,
                 cooperation::TeamTarget& out) noexcept {
  const control::TaskReference r = trajectory.evaluate(t_s);
  out.object.R_world = r.pose.R_world;
  out.object.p_world_m = r.pose.p_world;
  out.object.xdot << r.omega_rad_s, r.v_m_s;
  out.object.xddot << r.domega_rad_s2, r.a_m_s2;
  out.w_c_d.setZero();
  out.w_int_d = team.w_int_d;
}

}  // namespace tandem::team
