#include "control/task_plan.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tandem::control {
namespace {

void require_unit(const Vec3& v, const char* what) {
  if (!v.allFinite() || std::abs(v.norm() - 1.0) > 1e-6)
    throw std::invalid_argument(std::string("task: ") + what + " must be a unit vector");
}

void require_orthogonal(const Vec3& a, const Vec3& b, const char* what) {
  if (std::abs(a.dot(b)) > 1e-6)
    throw std::invalid_argument(std::string("task: ") + what + " must be orthogonal");
}

}  // namespace

TaskTarget to_target(const TaskReference& ref) noexcept {
  TaskTarget t;
  t.R_world = ref.pose.R_world;
  t.p_world_m = ref.pose.p_world;
  t.xdot << ref.omega_rad_s, ref.v_m_s;
  t.xddot << ref.domega_rad_s2, ref.a_m_s2;
  return t;
}

namespace {

WipePattern wipe_pattern(const WipeSpec& w) noexcept {
  WipePattern pat;
  // WipePattern steps along -y of its task frame.
  pat.R_world_task.col(0) = w.stroke_dir;
  pat.R_world_task.col(1) = -w.step_dir;
  pat.R_world_task.col(2) = w.push_dir;
  pat.p_world_task = w.contact_point_m;
  pat.R_world_tool = w.R_world_tool;
  pat.width_m = w.width_m;
  pat.step_m = w.step_m;
  pat.strokes = w.strokes;
  return pat;
}

/// A hold of `s` seconds at the end of `t` (none for 0).
bool hold(Trajectory& t, double s) noexcept {
  return s == 0.0 || t.append(t.end_pose(), s);
}

bool finite(const Pose& p) noexcept {
  return p.R_world.allFinite() && p.p_world.allFinite();
}

/// Everything about the spec that does not depend on the start pose.
void check_spec(const TaskSpec& spec) {
  if (!(spec.final_hold_s >= 0.0) || !std::isfinite(spec.final_hold_s))
    throw std::invalid_argument("task: the final hold must be >= 0 s");
  if (spec.repeat && spec.kind != TaskSpec::Kind::kWipe)
    throw std::invalid_argument("task: only a wipe can repeat");
  switch (spec.kind) {
    case TaskSpec::Kind::kHold:
      break;
    case TaskSpec::Kind::kReach:
      if (spec.waypoint_count == 0 || spec.waypoint_count > spec.waypoints.size())
        throw std::invalid_argument("task: a reach needs 1.." + std::to_string(spec.waypoints.size()) +
                                    " waypoints");
      break;
    case TaskSpec::Kind::kWipe: {
      const WipeSpec& w = spec.wipe;
      require_unit(w.push_dir, "wipe push_dir");
      require_unit(w.stroke_dir, "wipe stroke_dir");
      require_unit(w.step_dir, "wipe step_dir");
      require_orthogonal(w.push_dir, w.stroke_dir, "wipe push_dir and stroke_dir");
      require_orthogonal(w.push_dir, w.step_dir, "wipe push_dir and step_dir");
      require_orthogonal(w.stroke_dir, w.step_dir, "wipe stroke_dir and step_dir");
      if (!(w.force_N > 0.0) || !(w.settle_s >= 0.0) || !(w.approach_gap_m >= 0.0))
        throw std::invalid_argument("task: wipe force must be > 0, settle and approach gap >= 0");
      check_wipe_pattern(wipe_pattern(w));
      break;
    }
  }
}

}  // namespace

TaskPlan::TaskPlan(const TaskSpec& spec, const Pose& start) : spec_(spec), free_(start), contact_(start) {
  check_spec(spec_);
  if (!finite(start)) throw std::invalid_argument("task: the start pose is not finite");
  if (!rebuild(start))
    throw std::length_error(
        "task: the plan cannot be built from the start pose: a move that cannot be timed "
        "(check the move limits) or more than " +
        std::to_string(Trajectory::kMaxSegments) + " trajectory segments");
}

bool TaskPlan::rebuild(const Pose& start) noexcept {
  const TaskSpec& spec = spec_;
  if (!finite(start)) return false;
  free_.reset(start);
  contact_.reset(start);
  settle_s_ = 0.0;
  bool ok = true;
  switch (spec.kind) {
    case TaskSpec::Kind::kHold:
      break;
    case TaskSpec::Kind::kReach:
      for (std::size_t i = 0; i < spec.waypoint_count && ok; ++i) {
        Pose to = spec.waypoints[i].pose;
        if (spec.waypoints_relative) {
          to.p_world = start.p_world + to.p_world;
          to.R_world = to.R_world * start.R_world;
        }
        ok = free_.append(to, spec.limits);
        if (ok && spec.waypoints[i].hold_s > 0.0)
          ok = free_.append(free_.end_pose(), spec.waypoints[i].hold_s);
      }
      break;
    case TaskSpec::Kind::kWipe: {
      const WipeSpec& w = spec.wipe;
      // Approach to just before the surface in free space; the contact is
      // then found under force control at the approach speed of THEORY 4.3.
      ok = free_.append(Pose{w.R_world_tool, w.contact_point_m - w.approach_gap_m * w.push_dir},
                        spec.limits) &&
           free_.append(free_.end_pose(), 0.5);
      contact_.reset(Pose{w.R_world_tool, w.contact_point_m});
      settle_s_ = w.settle_s;
      if (ok && w.settle_s > 0.0) ok = contact_.append(contact_.end_pose(), w.settle_s);
      const WipePattern pat = wipe_pattern(w);
      ok = ok && append_wipe(contact_, pat, spec.limits);
      // A round ends where it began, at rest, so going round again is
      // continuous in pose and velocity.
      ok = ok && (spec.repeat ? contact_.append(Pose{w.R_world_tool, w.contact_point_m}, spec.limits)
                              : hold(contact_, spec.final_hold_s));
      R_task_ = pat.R_world_task;
      axes_ = Vec6::Ones();
      axes_(5) = 0.0;
      f_d_.setZero();
      f_d_.tail<3>() = w.force_N * w.push_dir;
      return ok;
    }
  }
  return ok && hold(free_, spec.final_hold_s);
}

TaskStep TaskPlan::evaluate(double t_s) const noexcept {
  TaskStep s;
  const double t_press = free_.duration_s();
  if (!has_force() || t_s < t_press) {
    s.target = to_target(free_.evaluate(t_s));
    s.phase = t_s >= duration_s() ? TaskPhase::kDone : TaskPhase::kFree;
    return s;
  }
  double tc = t_s - t_press;
  const double round_s = contact_.duration_s() - settle_s_;
  const bool again = repeats() && tc >= contact_.duration_s() && round_s > 0.0;
  if (again) tc = settle_s_ + std::fmod(tc - settle_s_, round_s);
  s.target = to_target(contact_.evaluate(tc));
  s.force = true;
  s.phase = t_s >= duration_s() && !again ? TaskPhase::kDone
                                          : (tc < settle_s_ ? TaskPhase::kPress : TaskPhase::kWipe);
  return s;
}

}  // namespace tandem::control
