#pragma once
// Smooth Cartesian trajectories for the operational-space task: a chain of
// minimum-jerk segments (C² everywhere, at rest at each waypoint) between
// poses, with constant-axis orientation interpolation. The throwing builders
// (move_to, hold) are for configuration time; append() and append_wipe()
// say no with a false instead, for the RT thread; evaluation is RT-safe.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <stdexcept>

namespace tandem::control {

struct Pose {
  Eigen::Matrix3d R_world = Eigen::Matrix3d::Identity();  ///< orientation of E in W
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();      ///< position of P in W, m
};

/// Desired task state at one instant, world frame (THEORY.md 1.3).
struct TaskReference {
  Pose pose;
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d domega_rad_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_m_s2 = Eigen::Vector3d::Zero();
};

/// One minimum-jerk move from `from` to `to` in `duration_s`.
struct CartesianSegment {
  Pose from;
  Eigen::Vector3d dp_m = Eigen::Vector3d::Zero();            ///< to.p - from.p
  Eigen::Vector3d rot_axis_angle = Eigen::Vector3d::Zero();  ///< θu of R_to R_fromᵀ (world)
  double duration_s = 1.0;

  /// @throws std::invalid_argument if duration_s <= 0 or not finite.
  static CartesianSegment between(const Pose& from, const Pose& to, double duration_s);
  /// State at time t since the segment start (clamped). RT-safe.
  [[nodiscard]] TaskReference evaluate(double t_s) const noexcept;
};

/// Limits used to time a move: the slowest of the speed and acceleration
/// limits, for the linear and the angular part, sets the duration.
struct MoveLimits {
  double v_max_m_s = 0.25;
  double a_max_m_s2 = 1.0;
  double w_max_rad_s = 0.5;
  double dw_max_rad_s2 = 2.0;
  double min_duration_s = 0.2;
};

/// Shortest minimum-jerk duration honouring `limits` for a move from -> to. RT-safe.
[[nodiscard]] double min_jerk_duration(const Pose& from, const Pose& to, const MoveLimits& limits) noexcept;

/// A fixed-capacity chain of segments (no allocation after construction).
class Trajectory {
 public:
  static constexpr std::size_t kMaxSegments = 128;

  /// Starts at rest at `start`.
  explicit Trajectory(const Pose& start) noexcept : end_(start) {}
  /// Empties the chain and starts again at rest at `start`. RT-safe.
  void reset(const Pose& start) noexcept {
    count_ = 0;
    total_s_ = 0.0;
    end_ = start;
  }

  /// Appends a move to `to`, timed by `limits`; returns its duration.
  /// @throws std::length_error when kMaxSegments is reached.
  double move_to(const Pose& to, const MoveLimits& limits);
  /// Appends a move of a given duration. @throws as above and for duration <= 0.
  void move_to(const Pose& to, double duration_s);
  /// Holds the current end pose for duration_s. @throws as move_to.
  void hold(double duration_s);
  /// move_to without exceptions: false, and nothing appended, for a
  /// duration that is not finite and > 0 or a full chain. RT-safe.
  [[nodiscard]] bool append(const Pose& to, double duration_s) noexcept;
  /// The same, timed by `limits` (min_jerk_duration). RT-safe.
  [[nodiscard]] bool append(const Pose& to, const MoveLimits& limits) noexcept;

  [[nodiscard]] double duration_s() const noexcept { return total_s_; }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] const Pose& end_pose() const noexcept { return end_; }

  /// Desired state at t (s since the trajectory start); before 0 the start,
  /// after the end the final pose at rest. RT-safe, O(log n).
  [[nodiscard]] TaskReference evaluate(double t_s) const noexcept;

 private:
  std::array<CartesianSegment, kMaxSegments> segments_{};
  std::array<double, kMaxSegments> start_s_{};
  std::size_t count_ = 0;
  double total_s_ = 0.0;
  Pose end_;
};

/// A wiping pattern on a planar surface: horizontal strokes of `width_m`
/// across the task frame's x axis, stepping `step_m` along -y between
/// strokes, `strokes` strokes in all (boustrophedon), starting at the task
/// frame origin. The tool orientation is held constant (R_world_tool).
struct WipePattern {
  Eigen::Matrix3d R_world_task =
      Eigen::Matrix3d::Identity();  ///< x: stroke direction, y: step direction (+), z: surface normal
  Eigen::Vector3d p_world_task = Eigen::Vector3d::Zero();  ///< first stroke's start point on the surface
  Eigen::Matrix3d R_world_tool = Eigen::Matrix3d::Identity();
  double width_m = 1.5;
  double step_m = 0.1;
  int strokes = 3;
  double standoff_m = 0.0;  ///< offset along the task z (e.g. negative to press)
};

/// @throws std::invalid_argument for width/step <= 0 or strokes < 1.
void check_wipe_pattern(const WipePattern& pattern);
/// Appends the pattern to `traj` (first a move to the start point); false
/// if the pattern fails check_wipe_pattern() or does not fit. RT-safe.
[[nodiscard]] bool append_wipe(Trajectory& traj, const WipePattern& pattern,
                               const MoveLimits& limits) noexcept;

}  // namespace tandem::control
