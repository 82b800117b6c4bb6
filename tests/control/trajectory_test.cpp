#include "control/trajectory.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "control/min_jerk.hpp"
#include "control/orientation_error.hpp"

namespace tandem::control {
namespace {

TEST(MinJerk, BoundaryConditionsAndPeaks) {
  const double T = 2.0;
  EXPECT_EQ(min_jerk(0.0, T).s, 0.0);
  EXPECT_EQ(min_jerk(T, T).s, 1.0);
  EXPECT_NEAR(min_jerk(1e-9, T).ds_1_s, 0.0, 1e-12);
  EXPECT_NEAR(min_jerk(T - 1e-9, T).dds_1_s2, 0.0, 1e-6);
  EXPECT_NEAR(min_jerk(0.5 * T, T).ds_1_s, min_jerk_peak_speed(T), 1e-12);
  // Peak acceleration at τ = (3 - √3)/6.
  EXPECT_NEAR(min_jerk((3.0 - std::sqrt(3.0)) / 6.0 * T, T).dds_1_s2, min_jerk_peak_accel(T), 1e-12);
}

TEST(MinJerk, DerivativesMatchFiniteDifferences) {
  const double T = 1.7, h = 1e-6;
  for (double t = 0.05; t < T; t += 0.1) {
    const Scaling a = min_jerk(t - h, T), b = min_jerk(t + h, T), c = min_jerk(t, T);
    EXPECT_NEAR((b.s - a.s) / (2 * h), c.ds_1_s, 1e-7);
    EXPECT_NEAR((b.ds_1_s - a.ds_1_s) / (2 * h), c.dds_1_s2, 1e-6);
  }
}

Pose pose(double x, double y, double z, double yaw) {
  Pose p;
  p.p_world = {x, y, z};
  p.R_world = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
              Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return p;
}

// The reference's ω, v, a, ω̇ are the time derivatives of its pose, and the
// chain is C² across segment junctions (checked by finite differences over
// the whole trajectory, junctions included).
TEST(Trajectory, DerivativesConsistentAndContinuous) {
  Trajectory traj(pose(0, 0, 1, 0));
  traj.move_to(pose(0.5, 0.2, 1.1, 0.4), 1.5);
  traj.move_to(pose(0.5, -0.6, 0.9, -0.3), 2.0);
  traj.hold(0.5);
  ASSERT_EQ(traj.size(), 3u);
  ASSERT_DOUBLE_EQ(traj.duration_s(), 4.0);
  const double h = 1e-5;
  for (double t = 0.0; t <= 4.0; t += 0.01) {
    const TaskReference a = traj.evaluate(t - h), b = traj.evaluate(t + h), c = traj.evaluate(t);
    EXPECT_LT(((b.pose.p_world - a.pose.p_world) / (2 * h) - c.v_m_s).norm(), 1e-6) << t;
    // Min-jerk chains are C² but not C³: at a junction the jerk jumps by up
    // to ~|Δj| = 60 L/T³ ≈ 10 m/s³ here, so the central difference of a is off
    // by h·|Δj|/4 ≈ 3e-5 there (1e-5 elsewhere would do). Continuity itself
    // is checked with a one-sided limit below.
    EXPECT_LT(((b.v_m_s - a.v_m_s) / (2 * h) - c.a_m_s2).norm(), 1e-4) << t;
    const Eigen::Vector3d w_fd = orientation_error(b.pose.R_world, a.pose.R_world) / (2 * h);
    EXPECT_LT((w_fd - c.omega_rad_s).norm(), 1e-6) << t;
    EXPECT_LT(((b.omega_rad_s - a.omega_rad_s) / (2 * h) - c.domega_rad_s2).norm(), 1e-4) << t;
  }
  for (double t_j : {1.5, 3.5}) {  // junctions: a and ω̇ continuous
    const TaskReference l = traj.evaluate(t_j - 1e-9), r = traj.evaluate(t_j + 1e-9);
    EXPECT_LT((l.a_m_s2 - r.a_m_s2).norm(), 1e-7);
    EXPECT_LT((l.domega_rad_s2 - r.domega_rad_s2).norm(), 1e-7);
    EXPECT_LT((l.v_m_s - r.v_m_s).norm(), 1e-12);
  }
  const TaskReference end = traj.evaluate(10.0);
  EXPECT_LT((end.pose.p_world - Eigen::Vector3d(0.5, -0.6, 0.9)).norm(), 1e-15);
  EXPECT_EQ(end.v_m_s.norm(), 0.0);
}

TEST(Trajectory, TimedMovesHonourLimits) {
  const MoveLimits lim{0.3, 1.0, 0.5, 2.0, 0.2};
  Trajectory traj(pose(0, 0, 1, 0));
  traj.move_to(pose(1.5, 0, 1, 0), lim);
  traj.move_to(pose(1.5, 0, 1, 1.2), lim);
  double v_peak = 0, a_peak = 0, w_peak = 0;
  for (double t = 0; t < traj.duration_s(); t += 1e-3) {
    const TaskReference r = traj.evaluate(t);
    v_peak = std::max(v_peak, r.v_m_s.norm());
    a_peak = std::max(a_peak, r.a_m_s2.norm());
    w_peak = std::max(w_peak, r.omega_rad_s.norm());
  }
  EXPECT_LE(v_peak, 0.3 + 1e-9);
  EXPECT_LE(a_peak, 1.0 + 1e-9);
  EXPECT_LE(w_peak, 0.5 + 1e-9);
  EXPECT_GT(v_peak, 0.29);  // the speed limit is what timed the 1.5 m move
}

TEST(Trajectory, RejectsBadInput) {
  Trajectory traj(pose(0, 0, 1, 0));
  EXPECT_THROW(traj.move_to(pose(1, 0, 1, 0), 0.0), std::invalid_argument);
  EXPECT_THROW(traj.move_to(pose(1, 0, 1, 0), std::nan("")), std::invalid_argument);
  for (std::size_t i = 0; i < Trajectory::kMaxSegments; ++i) traj.hold(0.1);
  EXPECT_THROW(traj.hold(0.1), std::length_error);
}

TEST(Trajectory, AppendRefusesTheSameInputWithoutThrowing) {
  Trajectory traj(pose(0, 0, 1, 0));
  const Pose to = pose(1, 0, 1, 0);
  static_assert(noexcept(traj.append(to, 1.0)));
  EXPECT_FALSE(traj.append(pose(1, 0, 1, 0), 0.0));
  EXPECT_FALSE(traj.append(pose(1, 0, 1, 0), std::nan("")));
  EXPECT_FALSE(traj.append(pose(1, 0, 1, 0), std::numeric_limits<double>::infinity()));
  EXPECT_EQ(traj.size(), 0u);
  for (std::size_t i = 0; i < Trajectory::kMaxSegments; ++i) ASSERT_TRUE(traj.append(traj.end_pose(), 0.1));
  EXPECT_FALSE(traj.append(traj.end_pose(), 0.1));
  EXPECT_EQ(traj.size(), Trajectory::kMaxSegments);
  EXPECT_NEAR(traj.duration_s(), 0.1 * Trajectory::kMaxSegments, 1e-9);
}

// Whiteboard-like pattern: vertical board in the world x-z plane, strokes
// along world x, stepping down along world -z.
TEST(WipePattern, CoversTheWidthOnThePlane) {
  WipePattern w;
  w.R_world_task.col(0) = Eigen::Vector3d::UnitX();
  w.R_world_task.col(1) = Eigen::Vector3d::UnitZ();
  w.R_world_task.col(2) = -Eigen::Vector3d::UnitY();
  w.p_world_task = {-0.75, 1.0, 1.4};
  w.width_m = 1.5;
  w.step_m = 0.15;
  w.strokes = 3;
  Trajectory traj(pose(0, 0.6, 1.2, 0));
  ASSERT_TRUE(append_wipe(traj, w, MoveLimits{}));
  EXPECT_EQ(traj.size(), 1u + 3u + 2u);
  double x_min = 1e9, x_max = -1e9;
  // After the approach segment every point lies on the board plane y = 1.
  double t0 = min_jerk_duration(pose(0, 0.6, 1.2, 0), Pose{w.R_world_tool, w.p_world_task}, MoveLimits{});
  for (double t = t0; t <= traj.duration_s(); t += 0.01) {
    const TaskReference r = traj.evaluate(t);
    EXPECT_NEAR(r.pose.p_world.y(), 1.0, 1e-12);
    x_min = std::min(x_min, r.pose.p_world.x());
    x_max = std::max(x_max, r.pose.p_world.x());
  }
  EXPECT_NEAR(x_max - x_min, 1.5, 1e-9);
  EXPECT_NEAR(traj.end_pose().p_world.z(), 1.4 - 0.3, 1e-12);
  WipePattern bad = w;
  bad.strokes = 0;
  EXPECT_THROW(check_wipe_pattern(bad), std::invalid_argument);
  const std::size_t before = traj.size();
  EXPECT_FALSE(append_wipe(traj, bad, MoveLimits{}));  // and on the RT path, no exception
  EXPECT_EQ(traj.size(), before);
}

}  // namespace
}  // namespace tandem::control
