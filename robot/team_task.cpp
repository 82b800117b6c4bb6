#include "robot/team_task.hpp"

#include <algorithm>

#include "cooperation/object_estimate.hpp"
#include "schema/config_error.hpp"
#include "team/team_trajectory.hpp"

namespace tandem::robot {

TeamTask::TeamTask(const team::TeamFile& team, const std::string& vehicle)
    : team_(team), grasp_(team.grasp_of(vehicle)), start_s_(team.start_delay_s) {
  if (grasp_ < 0) {
    std::string names;
    for (const team::TeamGrasp& g : team.grasps) names += (names.empty() ? "" : ", ") + g.vehicle;
    throw schema::ConfigError(team.file + ": grasps: no grasp is held by vehicle \"" + vehicle +
                              "\" (the team's vehicles: " + names + ")");
  }
  try {
    law_.emplace(*team.linkage, *team.object, grasp_,
                 team.grasps[static_cast<std::size_t>(grasp_)].frame.R_O_G, team.gains);
  } catch (const std::exception& e) {
    throw schema::ConfigError(team.file + ": " + e.what());
  }
  // Built once now, so a motion that cannot be built is refused before the RT thread.
  trajectory_ = team::object_trajectory(team_, control::Pose{});
}

bool TeamTask::start(const cooperation::Mat3& R_W_G, const cooperation::Vec3& p_W_G_m) noexcept {
  const cooperation::ObjectEstimate o = cooperation::object_from_grasp(
      team_.grasps[static_cast<std::size_t>(grasp_)].frame, R_W_G, p_W_G_m, cooperation::Vec6::Zero());
  if (!o.R_W_O.allFinite() || !o.p_W_O_m.allFinite()) return false;
  started_ = team::rebuild_object_trajectory(team_, control::Pose{o.R_W_O, o.p_W_O_m}, trajectory_);
  return started_;
}

void TeamTask::target(double clock_s, cooperation::TeamTarget& out) const noexcept {
  team::team_target(trajectory_, team_, std::max(0.0, clock_s - start_s_), out);
}

}  // namespace tandem::robot
