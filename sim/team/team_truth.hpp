#pragma once
// The ground truth of a team run, from MuJoCo's world (sim::TeamPlant): the
// object's pose against the team file's motion, each weld's wrench
// decomposed by the virtual linkage into resultant and internal parts
// against the desired internal forces, the largest grasp force and object
// speed, the paths for the plots. The motion's reference starts where the
// object is at the common start, on the controllers' team clock: the plant's
// time (tandem-rt --clock plant) or CLOCK_REALTIME when each step was taken
// (tandem-rt on its real-time clock; TeamSim::set_realtime_team_clock).
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "control/trajectory.hpp"
#include "sim/team_plant.hpp"
#include "sim/vehicle/sim_vehicle.hpp"
#include "team/team_file.hpp"

namespace tandem::sim {

/// Ground truth of a team run: MuJoCo's object and welds, not what the controllers measured.
struct TeamReport {
  std::uint64_t steps = 0;
  double sim_time_s = 0.0;
  double first_enabled_s = -1.0;   ///< every drive of every member operation-enabled
  double safe_stop_seen_s = -1.0;  ///< first drive of any member leaving operation-enabled after that
  double all_disabled_s = -1.0;    ///< every drive of every member disabled after that
  std::vector<SimReport> members;  ///< per vehicle, in team-file order (over CAN)
  LoopGaps gaps;
  /// The carry window: from hold_start_s after the common start to the end of the object's motion.
  std::uint64_t samples = 0;
  double sum_pos2_m2 = 0.0, max_pos_m = 0.0, sum_ang2_rad2 = 0.0, max_ang_rad = 0.0;
  /// Per internal component (VirtualLinkage::internal_name order): Σ (w_int − w_int,d)², max |·|.
  std::vector<double> sum_int_err2, max_int_err;
  std::vector<std::string> internal_names;
  /// Worst linkage member's tension error per sample: Σ of its square, its max.
  double sum_tension_err2_N2 = 0.0, max_tension_err_N = 0.0;
  /// Whole run: the largest grasp force any weld carried and the object's largest speed.
  double max_grasp_force_N = 0.0, max_object_speed_m_s = 0.0, max_object_rate_rad_s = 0.0;
  /// From the first drive leaving operation-enabled on (a safe stop): the
  /// largest grasp force, the object's largest speed and how far it moved
  /// from where it was then ("the object is not thrown").
  double max_grasp_force_after_stop_N = 0.0, max_object_speed_after_stop_m_s = 0.0;
  double object_travel_after_stop_m = 0.0;
  double object_speed_at_stop_m_s = 0.0;
  Eigen::Vector3d object_at_stop_m = Eigen::Vector3d::Zero();
  /// At the end of the motion (its final hold), before the drives stop: the object against the trajectory's
  /// end, and its speed.
  double end_pos_err_m = 0.0, end_speed_m_s = 0.0;
  double start_clock_s = 0.0;  ///< the common start the reference used
  /// Where the object started and where the bases went.
  Eigen::Vector3d object_start_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> object_path_m;       ///< every 10 ms
  std::vector<std::vector<Eigen::Vector3d>> bases;  ///< per member, x, y, yaw every 10 ms
  std::vector<std::vector<double>> internal_path;   ///< per 10 ms sample: time, then every component
  std::vector<std::vector<double>> grasp_path;  ///< per 10 ms sample: time, then each weld's [m; f] (world)

  [[nodiscard]] double rms_pos_m() const noexcept;
  [[nodiscard]] double rms_ang_rad() const noexcept;
  [[nodiscard]] double rms_tension_err_N() const noexcept;
  [[nodiscard]] double rms_int_err(std::size_t k) const noexcept;
};

class TeamTruth {
 public:
  TeamTruth(const team::TeamFile& team, TeamPlant& plant, const Eigen::Vector3d& object_start_m);

  /// After a world step at `sim_time_s`, `team_clock_s` on the controllers'
  /// team clock: `drives_up` every vehicle's drives have been enabled
  /// (once), `enabled` of `drives` are enabled now.
  void measure(double sim_time_s, double team_clock_s, bool drives_up, std::size_t enabled,
               std::size_t drives);
  /// The common start the vehicles were sent (tandem-team; default
  /// start_delay_s). The reference starts there, anchored where the object
  /// is then: the vehicles took its pose from their grasps at their switch
  /// to the grasp law and have held it since.
  void set_start(double start_clock_s) noexcept;
  [[nodiscard]] const TeamReport& report() const noexcept { return report_; }
  [[nodiscard]] TeamReport& report() noexcept { return report_; }

 private:
  const team::TeamFile& team_;
  TeamPlant& plant_;
  TeamReport report_;
  std::optional<control::Trajectory> trajectory_;  ///< anchored at the start
  double start_s_ = 0.0;
};

}  // namespace tandem::sim
