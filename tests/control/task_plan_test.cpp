// control::TaskPlan: phases, relative waypoints, the force-task frame, and
// rebuild() reproducing the constructor from another start.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <limits>
#include <numbers>

#include "control/task_plan.hpp"

namespace tandem::control {
namespace {

Pose start_pose() {
  Pose p;
  p.R_world = Eigen::AngleAxisd(0.3, Vec3::UnitY()).toRotationMatrix();
  p.p_world = {0.6, -0.2, 1.2};
  return p;
}

TaskSpec reach_spec() {
  TaskSpec s;
  s.kind = TaskSpec::Kind::kReach;
  s.waypoints_relative = true;
  s.waypoint_count = 1;
  s.waypoints[0].pose.p_world = {0.25, 0.30, -0.15};
  s.final_hold_s = 3.0;
  return s;
}

TEST(TaskPlan, RelativeReachEndsAtStartPlusOffsetAndRestsExactly) {
  const Pose start = start_pose();
  const TaskPlan plan(reach_spec(), start);
  const TaskStep end = plan.evaluate(plan.duration_s() - 1e-3);
  EXPECT_LT((end.target.p_world_m - (start.p_world + Vec3(0.25, 0.30, -0.15))).norm(), 1e-12);
  EXPECT_LT((end.target.R_world - start.R_world).norm(), 1e-12);
  // The final hold is at rest: velocity and acceleration (numerically) zero.
  const TaskStep hold = plan.evaluate(plan.duration_s() - 1.0);
  EXPECT_LT(hold.target.xdot.norm(), 1e-9);
  EXPECT_LT(hold.target.xddot.norm(), 1e-9);
  EXPECT_EQ(hold.phase, TaskPhase::kFree);
  EXPECT_FALSE(hold.force);
  EXPECT_EQ(plan.evaluate(plan.duration_s() + 0.1).phase, TaskPhase::kDone);
}

TEST(TaskPlan, WipePhasesAndForceFrame) {
  TaskSpec s;
  s.kind = TaskSpec::Kind::kWipe;
  s.wipe.push_dir = Vec3::UnitX();
  s.wipe.stroke_dir = Vec3::UnitY();
  s.wipe.step_dir = Vec3::UnitZ();
  s.wipe.contact_point_m = {0.79, -0.75, 1.55};
  s.wipe.R_world_tool = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()).toRotationMatrix();
  s.wipe.force_N = 10.0;
  const TaskPlan plan(s, start_pose());
  ASSERT_TRUE(plan.has_force());
  EXPECT_EQ(plan.evaluate(0.5 * plan.press_start_s()).phase, TaskPhase::kFree);
  const TaskStep press = plan.evaluate(plan.press_start_s() + 0.1);
  EXPECT_EQ(press.phase, TaskPhase::kPress);
  EXPECT_TRUE(press.force);
  EXPECT_LT((press.target.p_world_m - s.wipe.contact_point_m).norm(), 1e-12);
  EXPECT_EQ(plan.evaluate(plan.wipe_start_s() + 0.1).phase, TaskPhase::kWipe);
  // The free-space approach stops the gap short of the surface.
  const TaskStep before = plan.evaluate(plan.press_start_s() - 1e-3);
  EXPECT_NEAR((s.wipe.contact_point_m - before.target.p_world_m).dot(s.wipe.push_dir), s.wipe.approach_gap_m,
              1e-9);
  // Only the normal (task z, = push_dir) is force controlled; f_d pushes along it.
  EXPECT_EQ(plan.motion_axes(), (Vec6() << 1, 1, 1, 1, 1, 0).finished());
  EXPECT_LT((plan.R_world_task().col(2) - s.wipe.push_dir).norm(), 1e-15);
  EXPECT_LT((plan.f_desired().tail<3>() - 10.0 * s.wipe.push_dir).norm(), 1e-15);
  // The strokes move along stroke_dir and step along step_dir, in the plane.
  double max_stroke = 0, max_step = 0, max_normal = 0;
  for (double t = plan.wipe_start_s(); t < plan.duration_s(); t += 0.01) {
    const Vec3 d = plan.evaluate(t).target.p_world_m - s.wipe.contact_point_m;
    max_stroke = std::max(max_stroke, d.dot(s.wipe.stroke_dir));
    max_step = std::max(max_step, d.dot(s.wipe.step_dir));
    max_normal = std::max(max_normal, std::abs(d.dot(s.wipe.push_dir)));
  }
  EXPECT_NEAR(max_stroke, s.wipe.width_m, 1e-9);
  EXPECT_NEAR(max_step, (s.wipe.strokes - 1) * s.wipe.step_m, 1e-9);
  EXPECT_LT(max_normal, 1e-12);
}

TEST(TaskPlan, RebuildFromAnotherStartEqualsConstruction) {
  Pose other = start_pose();
  other.p_world += Vec3(0.1, -0.05, 0.02);
  TaskPlan a(reach_spec(), start_pose());
  ASSERT_TRUE(a.rebuild(other));
  const TaskPlan b(reach_spec(), other);
  ASSERT_DOUBLE_EQ(a.duration_s(), b.duration_s());
  for (double t = 0; t < a.duration_s(); t += 0.05) {
    EXPECT_EQ(a.evaluate(t).target.p_world_m, b.evaluate(t).target.p_world_m) << t;
  }
}

TEST(TaskPlan, RebuildOnTheRtThreadSaysNoInsteadOfThrowing) {
  TaskPlan plan(reach_spec(), start_pose());
  Pose bad = start_pose();
  static_assert(noexcept(plan.rebuild(bad)));
  bad.p_world.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(plan.rebuild(bad));
  bad = start_pose();
  bad.R_world(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(plan.rebuild(bad));
  EXPECT_TRUE(plan.rebuild(start_pose()));  // usable again from a finite start
  const TaskPlan fresh(reach_spec(), start_pose());
  EXPECT_DOUBLE_EQ(plan.duration_s(), fresh.duration_s());
}

TEST(TaskPlan, ZeroFinalHoldMeansNoHold) {
  TaskSpec s = reach_spec();
  const TaskPlan held(s, start_pose());
  s.final_hold_s = 0.0;
  const TaskPlan none(s, start_pose());
  EXPECT_NEAR(held.duration_s() - none.duration_s(), 3.0, 1e-12);
  s.final_hold_s = -1.0;
  EXPECT_THROW(TaskPlan(s, start_pose()), std::invalid_argument);
}

TEST(TaskPlan, ARepeatingWipeGoesRoundAgainContinuouslyAndIsNeverDone) {
  TaskSpec s;
  s.kind = TaskSpec::Kind::kWipe;
  s.wipe.contact_point_m = {0.79, -0.75, 1.55};
  s.wipe.R_world_tool = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()).toRotationMatrix();
  s.wipe.strokes = 3;
  s.repeat = true;
  const TaskPlan plan(s, start_pose());
  ASSERT_TRUE(plan.repeats());
  const double round_s = plan.duration_s() - plan.wipe_start_s();
  ASSERT_GT(round_s, 3.0);
  // A round ends at the first stroke's start, at rest: where the next begins.
  const TaskStep end = plan.evaluate(plan.duration_s() - 1e-9);
  const TaskStep again = plan.evaluate(plan.duration_s() + 1e-9);
  EXPECT_LT((end.target.p_world_m - s.wipe.contact_point_m).norm(), 1e-6);
  EXPECT_LT((again.target.p_world_m - end.target.p_world_m).norm(), 1e-6);
  EXPECT_LT(again.target.xdot.norm(), 1e-6);
  // Many rounds on, the command is the first round's at the same place in it.
  for (const double into : {0.1, 0.37 * round_s, 0.9 * round_s}) {
    const TaskStep first = plan.evaluate(plan.wipe_start_s() + into);
    const TaskStep later = plan.evaluate(plan.wipe_start_s() + 25.0 * round_s + into);
    EXPECT_EQ(later.phase, TaskPhase::kWipe);
    EXPECT_TRUE(later.force);
    EXPECT_LT((later.target.p_world_m - first.target.p_world_m).norm(), 1e-6) << into;
  }
  // Without repeat the same spec ends.
  s.repeat = false;
  const TaskPlan once(s, start_pose());
  EXPECT_EQ(once.evaluate(once.duration_s() + 1.0).phase, TaskPhase::kDone);
  // Only a wipe repeats.
  TaskSpec r = reach_spec();
  r.repeat = true;
  EXPECT_THROW(TaskPlan(r, start_pose()), std::invalid_argument);
}

TEST(TaskPlan, MalformedSpecsAreRefused) {
  TaskSpec s;
  s.kind = TaskSpec::Kind::kReach;  // no waypoints
  EXPECT_THROW(TaskPlan(s, start_pose()), std::invalid_argument);
  s.kind = TaskSpec::Kind::kWipe;
  s.wipe.push_dir = Vec3(1, 1, 0);  // not unit
  EXPECT_THROW(TaskPlan(s, start_pose()), std::invalid_argument);
  s.wipe.push_dir = Vec3::UnitY();  // parallel to the stroke
  EXPECT_THROW(TaskPlan(s, start_pose()), std::invalid_argument);
}

}  // namespace
}  // namespace tandem::control
