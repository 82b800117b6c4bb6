#pragma once
// One vehicle's part of a team task (issue 15, THEORY.md 7.6): its grasp
// law (cooperation::GraspLaw, built from the team file before the RT thread
// starts) and the object's motion on the team clock. Nothing here is
// exchanged with the other vehicles while the team moves: the clock is the
// loop's (tandem-rt --clock plant: the plant's time, the same for every
// vehicle), the object's start pose comes from this vehicle's own grasp
// when its drives come up, and the law reads this vehicle's state only.
#include <optional>
#include <string>

#include "control/trajectory.hpp"
#include "cooperation/grasp_law.hpp"
#include "team/team_file.hpp"

namespace tandem::robot {

class TeamTask {
 public:
  /// @throws schema::ConfigError if `vehicle` holds no grasp of `team`, or
  ///         the law refuses the team's gains or geometry.
  TeamTask(const team::TeamFile& team, const std::string& vehicle);

  [[nodiscard]] const cooperation::GraspLaw& law() const noexcept { return *law_; }
  [[nodiscard]] const team::TeamFile& team() const noexcept { return team_; }
  [[nodiscard]] int grasp() const noexcept { return grasp_; }

  /// Anchors the object's motion at the object pose inferred from this
  /// vehicle's grasp (R_W_G, p_W_G: its operational frame). False if the
  /// pose is not finite or the motion does not fit. RT-safe.
  [[nodiscard]] bool start(const cooperation::Mat3& R_W_G, const cooperation::Vec3& p_W_G_m) noexcept;
  [[nodiscard]] bool started() const noexcept { return started_; }

  /// The team target at `clock_s` on the team clock: the start pose at rest
  /// until start_delay_s, then the object's motion. RT-safe.
  void target(double clock_s, cooperation::TeamTarget& out) const noexcept;
  /// The common start on the team clock (default: the file's start_delay_s,
  /// counted from the plant clock's zero; tandem-team sends one). Before the RT thread adopts it.
  void set_start_s(double start_s) noexcept { start_s_ = start_s; }
  /// Every vehicle switches from the task it had (the hold) to the grasp
  /// law, and takes the object's start pose from its grasp, in the same
  /// cycle: this long before the common start on the team clock (at once if
  /// that is past), so their start poses agree and the squeeze settles at
  /// rest before the motion.
  static constexpr double kSwitchLead_s = 1.0;
  [[nodiscard]] double switch_s() const noexcept {
    return start_s_ > kSwitchLead_s ? start_s_ - kSwitchLead_s : 0.0;
  }
  /// Team clock time at which the object's motion starts, and ends.
  [[nodiscard]] double start_s() const noexcept { return start_s_; }
  [[nodiscard]] double end_s() const noexcept { return start_s_ + trajectory_.duration_s(); }

 private:
  team::TeamFile team_;
  int grasp_ = -1;
  std::optional<cooperation::GraspLaw> law_;
  control::Trajectory trajectory_{control::Pose{}};
  bool started_ = false;
  double start_s_ = 0.0;
};

}  // namespace tandem::robot
