#pragma once
// A scene's task as the controller runs it: a free-space reach through
// waypoints, or a wipe (approach in free space, press with force control,
// boustrophedon strokes on the surface, hold). Built once from a TaskSpec
// before the RT thread starts (may throw); evaluate() is RT-safe and says
// which phase the task is in so the controller switches the force task on
// at the right cycle.
#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "control/op_space_law.hpp"
#include "control/trajectory.hpp"

namespace tandem::control {

/// A free-space waypoint, world frame.
struct Waypoint {
  Pose pose;
  double hold_s = 0.0;  ///< rest at the waypoint before the next move
};

/// A wipe on a planar surface (THEORY 4.4: motion in the plane, force along the normal).
struct WipeSpec {
  Vec3 push_dir = Vec3::UnitX();    ///< unit, world: the tool pushes along it (into the surface)
  Vec3 stroke_dir = Vec3::UnitY();  ///< unit, world, in the surface plane
  Vec3 step_dir = Vec3::UnitZ();    ///< unit, world, in the plane: where the next stroke lies
  Vec3 contact_point_m = Vec3::Zero();
  Mat3 R_world_tool = Mat3::Identity();
  double width_m = 1.5;
  double step_m = 0.1;
  int strokes = 3;
  double force_N = 10.0;
  double approach_gap_m = 0.005;  ///< free-space approach ends this far before the surface
  double settle_s = 2.5;          ///< pressing at the start point before the strokes
};

struct TaskSpec {
  enum class Kind { kHold, kReach, kWipe };
  Kind kind = Kind::kHold;
  MoveLimits limits;
  std::array<Waypoint, 16> waypoints{};  ///< kReach
  std::size_t waypoint_count = 0;
  /// Waypoints are offsets from the start pose: p = p_start + p_wp, R = R_wp R_start.
  bool waypoints_relative = false;
  WipeSpec wipe;              ///< kWipe
  double final_hold_s = 1.0;  ///< at rest at the end before the task reports done (0: none)
  /// kWipe only: after the last stroke the tool slides back along the
  /// surface to the first stroke's start and the strokes begin again, for
  /// ever (a soak run, scripts/soak): the task is never done, final_hold_s
  /// is not used.
  bool repeat = false;
};

enum class TaskPhase : std::uint8_t { kFree, kPress, kWipe, kDone };

/// One cycle's task command.
struct TaskStep {
  TaskTarget target;
  TaskPhase phase = TaskPhase::kFree;
  bool force = false;  ///< the force task is active (kPress, kWipe)
};

/// Target of a trajectory sample. RT-safe.
[[nodiscard]] TaskTarget to_target(const TaskReference& ref) noexcept;

class TaskPlan {
 public:
  /// @throws std::invalid_argument for a malformed spec (non-unit or
  /// non-orthogonal directions, too many waypoints, a negative final
  /// hold) or a start pose that is not finite, std::length_error if the
  /// trajectory does not fit.
  TaskPlan(const TaskSpec& spec, const Pose& start);

  /// The same task from another start pose, rebuilt in place (no
  /// allocation, no exception: called on the RT thread once the drives
  /// report where the robot is). False if `start` is not finite or a move
  /// from it cannot be timed; the plan is then unusable. RT-safe.
  [[nodiscard]] bool rebuild(const Pose& start) noexcept;

  /// The command at t (s since the task start). RT-safe.
  [[nodiscard]] TaskStep evaluate(double t_s) const noexcept;

  /// The task's length; a repeating wipe: its first round (approach,
  /// settle, strokes and the slide back), after which evaluate() goes round
  /// the strokes again.
  [[nodiscard]] double duration_s() const noexcept { return free_.duration_s() + contact_.duration_s(); }
  /// A repeating wipe: never done.
  [[nodiscard]] bool repeats() const noexcept { return spec_.kind == TaskSpec::Kind::kWipe && spec_.repeat; }
  /// When the force task starts (duration_s() if it never does).
  [[nodiscard]] double press_start_s() const noexcept { return free_.duration_s(); }
  /// When the strokes start (after the press has settled).
  [[nodiscard]] double wipe_start_s() const noexcept { return free_.duration_s() + settle_s_; }
  [[nodiscard]] bool has_force() const noexcept { return spec_.kind == TaskSpec::Kind::kWipe; }
  /// Compliance frame: x stroke, y against the step, z the push direction.
  [[nodiscard]] const Mat3& R_world_task() const noexcept { return R_task_; }
  /// σ per compliance axis (angular x,y,z, linear x,y,z): only linear z is force controlled.
  [[nodiscard]] const Vec6& motion_axes() const noexcept { return axes_; }
  /// Desired wrench of the robot on the surface, world, at P.
  [[nodiscard]] const Vec6& f_desired() const noexcept { return f_d_; }
  [[nodiscard]] const TaskSpec& spec() const noexcept { return spec_; }

 private:
  TaskSpec spec_;
  Trajectory free_;
  Trajectory contact_;
  double settle_s_ = 0.0;
  Mat3 R_task_ = Mat3::Identity();
  Vec6 axes_ = Vec6::Ones();
  Vec6 f_d_ = Vec6::Zero();
};

}  // namespace tandem::control
