// control::TaskErrorAccumulator, the one measurement of task error that the
// controller (its estimate) and tandem-sim (MuJoCo's ground truth) share:
// which samples count, and what is summed.
#include "control/task_error.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tandem::control {
namespace {

Pose start_pose() {
  Pose p;
  p.p_world = {0.6, -0.2, 1.2};
  return p;
}

TEST(TaskError, ReachCountsOnlyAfterTheReferenceRestedHalfASecond) {
  TaskSpec s;
  s.kind = TaskSpec::Kind::kReach;
  s.waypoints_relative = true;
  s.waypoint_count = 1;
  s.waypoints[0].pose.p_world = {0.2, 0.0, 0.0};
  s.final_hold_s = 2.0;
  const TaskPlan plan(s, start_pose());
  constexpr double dt = 1e-3;
  TaskErrorAccumulator acc(plan, dt);
  const Vec3 e(0.003, -0.004, 0.0);  // 5 mm
  std::uint64_t first_in = 0, steps = 0;
  for (double t = 0.0; t < plan.duration_s(); t += dt, ++steps) {
    if (acc.add(plan.evaluate(t), e, 0.01, Vec3(0.0, 0.0, 99.0)) && first_in == 0) first_in = steps;
  }
  const TaskErrorStats& st = acc.stats();
  // The 2 s hold, less the 0.5 s settling: about 1500 samples, none during the move.
  EXPECT_NEAR(static_cast<double>(st.samples), 1500.0, 3.0);
  EXPECT_NEAR(static_cast<double>(first_in) * dt, plan.duration_s() - 1.5, 3e-3);
  EXPECT_NEAR(st.rms_pos_m(), 0.005, 1e-12);
  EXPECT_NEAR(st.max_pos_m, 0.005, 1e-12);
  EXPECT_NEAR(st.rms_ang_rad(), 0.01, 1e-12);
  EXPECT_EQ(st.force_samples, 0U);  // no force task: the force is not read
  EXPECT_EQ(st.mean_force_N(), 0.0);
}

TEST(TaskError, WipeCountsTheStrokesWithInPlaneErrorAndNormalForce) {
  TaskSpec s;
  s.kind = TaskSpec::Kind::kWipe;
  s.wipe.push_dir = Vec3::UnitX();
  s.wipe.stroke_dir = Vec3::UnitY();
  s.wipe.step_dir = Vec3::UnitZ();
  s.wipe.contact_point_m = {0.79, -0.75, 1.55};
  s.wipe.force_N = 10.0;
  const TaskPlan plan(s, start_pose());
  constexpr double dt = 1e-3;
  TaskErrorAccumulator acc(plan, dt);
  std::uint64_t wipe_steps = 0;
  // 7 mm along the normal (not counted) + 3 mm in the plane; 12 N pushed, 1 N sideways.
  const Vec3 e(0.007, 0.003, 0.0), f(12.0, 1.0, 0.0);
  for (double t = 0.0; t < plan.duration_s(); t += dt) {
    const TaskStep step = plan.evaluate(t);
    wipe_steps += step.phase == TaskPhase::kWipe ? 1 : 0;
    EXPECT_EQ(acc.add(step, e, 0.0, f), step.phase == TaskPhase::kWipe);
  }
  const TaskErrorStats& st = acc.stats();
  ASSERT_GT(wipe_steps, 1000U);
  EXPECT_EQ(st.samples, wipe_steps);
  EXPECT_EQ(st.force_samples, wipe_steps);
  EXPECT_NEAR(st.rms_pos_m(), 0.003, 1e-12);
  EXPECT_NEAR(st.rms_force_err_N(), 2.0, 1e-12);
  EXPECT_NEAR(st.max_force_err_N, 2.0, 1e-12);
  EXPECT_NEAR(st.mean_force_N(), 12.0, 1e-12);
}

}  // namespace
}  // namespace tandem::control
