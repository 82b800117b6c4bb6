#include "team/team_trajectory.hpp"

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

namespace tandem::team {

bool rebuild_object_trajectory(const TeamFile& team, const control::Pose& start,
                               control::Trajectory& t) noexcept {
  t.reset(start);
  bool ok = team.hold_start_s <= 0.0 || t.append(start, team.hold_start_s);
  for (const TeamSegment& s : team.segments) {
    control::Pose to = t.end_pose();
    to.p_world += s.dp_m;
    to.R_world = Eigen::AngleAxisd(s.dyaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * to.R_world;
    ok = ok && t.append(to, s.duration_s);
    if (s.hold_s > 0.0) ok = ok && t.append(t.end_pose(), s.hold_s);
  }
  if (team.final_hold_s > 0.0) ok = ok && t.append(t.end_pose(), team.final_hold_s);
  return ok;
}

control::Trajectory object_trajectory(const TeamFile& team, const control::Pose& start) {
  control::Trajectory t(start);
  if (!rebuild_object_trajectory(team, start, t))
    throw std::length_error(team.file +
                            ": segments: the object's motion does not fit a trajectory (at most " +
                            std::to_string(control::Trajectory::kMaxSegments) + " moves and holds)");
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
