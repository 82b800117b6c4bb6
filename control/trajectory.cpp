#include "control/trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "control/min_jerk.hpp"
#include "control/orientation_error.hpp"

namespace tandem::control {
namespace {

bool valid_duration(double duration_s) noexcept {
  return duration_s > 0.0 && std::isfinite(duration_s);
}

void check_duration(double duration_s) {
  if (!valid_duration(duration_s)) {
    throw std::invalid_argument("trajectory: segment duration must be finite and > 0, got " +
                                std::to_string(duration_s));
  }
}

// Duration of a min-jerk move of length L under a speed and an acceleration
// limit: peak speed 15L/(8T), peak acceleration 10L/(√3 T²).
double duration_for(double length, double v_max, double a_max) noexcept {
  if (length <= 0.0) return 0.0;
  const double t_v = 15.0 * length / (8.0 * v_max);
  const double t_a = std::sqrt(10.0 * length / (std::sqrt(3.0) * a_max));
  return std::max(t_v, t_a);
}

CartesianSegment segment(const Pose& from, const Pose& to, double duration_s) noexcept {
  CartesianSegment seg;
  seg.from = from;
  seg.dp_m = to.p_world - from.p_world;
  seg.rot_axis_angle = orientation_error(to.R_world, from.R_world);
  seg.duration_s = duration_s;
  return seg;
}

}  // namespace

CartesianSegment CartesianSegment::between(const Pose& from, const Pose& to, double duration_s) {
  check_duration(duration_s);
  return segment(from, to, duration_s);
}

TaskReference CartesianSegment::evaluate(double t_s) const noexcept {
  const Scaling sc = min_jerk(t_s, duration_s);
  TaskReference ref;
  ref.pose.p_world = from.p_world + sc.s * dp_m;
  ref.v_m_s = sc.ds_1_s * dp_m;
  ref.a_m_s2 = sc.dds_1_s2 * dp_m;
  const double angle = rot_axis_angle.norm();
  if (angle > 0.0) {
    const Eigen::Vector3d axis = rot_axis_angle / angle;
    // R(s) = exp(s θ û) R_from: a rotation about a fixed world axis, so
    // ω = ṡ θ u and ω̇ = s̈ θ u exactly.
    ref.pose.R_world = Eigen::AngleAxisd(sc.s * angle, axis).toRotationMatrix() * from.R_world;
  } else {
    ref.pose.R_world = from.R_world;
  }
  ref.omega_rad_s = sc.ds_1_s * rot_axis_angle;
  ref.domega_rad_s2 = sc.dds_1_s2 * rot_axis_angle;
  return ref;
}

double min_jerk_duration(const Pose& from, const Pose& to, const MoveLimits& limits) noexcept {
  const double lin = duration_for((to.p_world - from.p_world).norm(), limits.v_max_m_s, limits.a_max_m_s2);
  const double ang = duration_for(orientation_error(to.R_world, from.R_world).norm(), limits.w_max_rad_s,
                                  limits.dw_max_rad_s2);
  return std::max({lin, ang, limits.min_duration_s});
}

double Trajectory::move_to(const Pose& to, const MoveLimits& limits) {
  const double d = min_jerk_duration(end_, to, limits);
  move_to(to, d);
  return d;
}

void Trajectory::move_to(const Pose& to, double duration_s) {
  if (count_ == kMaxSegments) {
    throw std::length_error("trajectory: more than " + std::to_string(kMaxSegments) + " segments");
  }
  check_duration(duration_s);
  (void)append(to, duration_s);
}

bool Trajectory::append(const Pose& to, double duration_s) noexcept {
  if (count_ == kMaxSegments || !valid_duration(duration_s)) return false;
  segments_[count_] = segment(end_, to, duration_s);
  start_s_[count_] = total_s_;
  ++count_;
  total_s_ += duration_s;
  end_ = to;
  return true;
}

bool Trajectory::append(const Pose& to, const MoveLimits& limits) noexcept {
  return append(to, min_jerk_duration(end_, to, limits));
}

void Trajectory::hold(double duration_s) {
  move_to(end_, duration_s);
}

TaskReference Trajectory::evaluate(double t_s) const noexcept {
  if (count_ == 0 || t_s >= total_s_) {
    TaskReference ref;
    ref.pose = end_;
    return ref;
  }
  if (t_s <= 0.0) return segments_[0].evaluate(0.0);
  // Last segment whose start is <= t.
  const auto it =
      std::upper_bound(start_s_.begin(), start_s_.begin() + static_cast<std::ptrdiff_t>(count_), t_s);
  const auto i = static_cast<std::size_t>(std::distance(start_s_.begin(), it)) - 1;
  return segments_[i].evaluate(t_s - start_s_[i]);
}

namespace {
bool valid_pattern(const WipePattern& p) noexcept {
  return p.width_m > 0.0 && p.step_m > 0.0 && p.strokes >= 1;
}
}  // namespace

void check_wipe_pattern(const WipePattern& pattern) {
  if (!valid_pattern(pattern))
    throw std::invalid_argument("wipe pattern: width and step must be > 0 and strokes >= 1");
}

bool append_wipe(Trajectory& traj, const WipePattern& pattern, const MoveLimits& limits) noexcept {
  if (!valid_pattern(pattern)) return false;
  const auto point = [&](double x, double y) {
    Pose p;
    p.R_world = pattern.R_world_tool;
    p.p_world = pattern.p_world_task + pattern.R_world_task * Eigen::Vector3d(x, y, pattern.standoff_m);
    return p;
  };
  bool ok = traj.append(point(0.0, 0.0), limits);
  double x = 0.0;
  for (int k = 0; k < pattern.strokes && ok; ++k) {
    const double y = -pattern.step_m * k;
    if (k > 0) ok = traj.append(point(x, y), limits);  // step down to the next stroke
    x = (x == 0.0) ? pattern.width_m : 0.0;
    ok = ok && traj.append(point(x, y), limits);  // the stroke
  }
  return ok;
}

}  // namespace tandem::control
