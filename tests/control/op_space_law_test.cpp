#include "control/op_space_law.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <random>

namespace tandem::control {
namespace {

constexpr int kN = 9;
using MatN = Eigen::Matrix<double, kN, kN>;
using VecN = Eigen::Matrix<double, kN, 1>;
using Mat6N = Eigen::Matrix<double, 6, kN>;

// An independent, dense reference of the operational-space quantities
// (THEORY 3.1) for random SPD A and full-rank J: explicit inverses, no
// shortcuts, so the law is checked against the definitions.
struct Reference {
  MatN A;
  VecN b, g;
  Mat6N J;
  Vec6 Jdot_qdot;
  Mat6 Lambda;
  Eigen::Matrix<double, kN, 6> Jbar;
  MatN N_T;
  Vec6 mu, p;

  explicit Reference(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const MatN M = MatN::NullaryExpr([&] { return u(rng); });
    A = M * M.transpose() + 0.5 * MatN::Identity();
    b = VecN::NullaryExpr([&] { return u(rng); });
    g = VecN::NullaryExpr([&] { return 10.0 * u(rng); });
    J = Mat6N::NullaryExpr([&] { return u(rng); });
    Jdot_qdot = Vec6::NullaryExpr([&] { return u(rng); });
    const MatN A_inv = A.inverse();
    Lambda = (J * A_inv * J.transpose()).inverse();
    Jbar = A_inv * J.transpose() * Lambda;
    N_T = MatN::Identity() - J.transpose() * Jbar.transpose();
    mu = Jbar.transpose() * b - Lambda * Jdot_qdot;
    p = Jbar.transpose() * g;
  }
};

// THEORY 10 test 16: with Γ = Jᵀ(Λf* + μ + p) + Nᵀ(Aφ₀ + b + g) the forward
// dynamics give J q̈ + J̇q̇ = f* and N q̈ = N φ₀.
TEST(OpSpaceLaw, ClosedLoopDecouplesTaskAndNullSpace) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Reference r(rng);
    const Vec6 f_star = Vec6::NullaryExpr([&] { return 5.0 * u(rng); });
    const VecN phi0 = VecN::NullaryExpr([&] { return 3.0 * u(rng); });

    const Vec6 F =
        unified_task_force(r.Lambda, r.mu, r.p, Mat6::Identity(), Mat6::Zero(), f_star, Vec6::Zero());
    VecN Gamma0, tau;
    posture_torque(r.A, phi0, r.b, r.g, Gamma0);
    task_torque(r.J, F, r.Jbar, Gamma0, tau);

    const VecN qdd = r.A.ldlt().solve(tau - r.b - r.g);
    const Vec6 xdd = r.J * qdd + r.Jdot_qdot;
    EXPECT_LT((xdd - f_star).norm(), 1e-8 * (1.0 + f_star.norm())) << trial;
    const MatN N = r.N_T.transpose();
    EXPECT_LT((N * qdd - N * phi0).norm(), 1e-8 * (1.0 + phi0.norm())) << trial;
  }
}

TEST(OpSpaceLaw, MotionCommandIsPdPlusFeedforwardAndSaturates) {
  TaskTarget target;
  target.p_world_m = {0.01, 0.0, 0.0};
  target.xddot(3) = 0.5;
  TaskState state;
  MotionGains gains;
  Vec6 e;
  const Vec6 f = motion_command(target, state, gains, &e);
  EXPECT_NEAR(e(3), 0.01, 1e-15);
  EXPECT_NEAR(f(3), 0.5 + 400.0 * 0.01, 1e-12);
  EXPECT_EQ(f.head<3>().norm(), 0.0);

  target.xddot.setZero();
  target.p_world_m = {1.0, 1.0, 0.0};  // far away: the linear part saturates at 10 m/s²
  target.R_world = Eigen::AngleAxisd(1.0, Vec3::UnitZ()).toRotationMatrix();
  const Vec6 fs = motion_command(target, state, gains);
  EXPECT_NEAR(fs.tail<3>().norm(), 10.0, 1e-12);
  EXPECT_NEAR(fs.head<3>().norm(), 20.0, 1e-12);
  EXPECT_GT(fs(2), 0.0);  // rotates towards the target about +z
  EXPECT_NEAR(fs(3), fs(4), 1e-12);
}

TEST(OpSpaceLaw, SelectionSplitsMotionAndForceAxes) {
  // Board normal along world -y: the task frame's z axis is world -y.
  Mat3 R;
  R.col(0) = Vec3::UnitX();
  R.col(1) = Vec3::UnitZ();
  R.col(2) = -Vec3::UnitY();
  Vec6 axes = Vec6::Ones();
  axes(5) = 0.0;  // linear z of the task frame is force controlled
  const Mat6 Omega = motion_selection(R, axes);
  EXPECT_LT((Omega * Omega - Omega).norm(), 1e-15);
  Vec6 push = Vec6::Zero();
  push(4) = 1.0;  // world y
  EXPECT_LT((Omega * push).norm(), 1e-15);
  Vec6 along = Vec6::Zero();
  along(3) = 1.0;  // world x
  EXPECT_LT((Omega * along - along).norm(), 1e-15);
}

TEST(OpSpaceLaw, ForceLoopSteadyStateAndDamping) {
  const Mat6 Lambda = Mat6::Identity() * 5.0;
  Vec6 fd = Vec6::Zero();
  fd(4) = 10.0;
  const ForceGains gains;
  // At rest with the desired force sensed, the command is exactly f_d.
  EXPECT_LT((force_command(fd, fd, Vec6::Zero(), Lambda, Mat6::Identity(), gains) - fd).norm(), 1e-15);
  // Under-pushing raises the command by K_f times the error.
  Vec6 fs = fd * 0.5;
  EXPECT_NEAR(force_command(fd, fs, Vec6::Zero(), Lambda, Mat6::Identity(), gains)(4), 10.0 + 0.2 * 5.0,
              1e-12);
  // Velocity along the axis is damped by Λ K_vf.
  Vec6 v = Vec6::Zero();
  v(4) = 0.01;
  EXPECT_NEAR(force_command(fd, fd, v, Lambda, Mat6::Identity(), gains)(4), 10.0 - 100.0 * 5.0 * 0.01, 1e-12);
  // Only the force-axis velocity is damped: a coupled Λ and motion along a
  // motion axis (world x) leave the force axis (world y) command at f_d.
  Mat6 L = Lambda;
  L(3, 4) = L(4, 3) = 2.0;
  Mat6 Omega_bar = Mat6::Zero();
  Omega_bar(4, 4) = 1.0;
  Vec6 v_tangent = Vec6::Zero();
  v_tangent(3) = 0.25;
  EXPECT_NEAR(force_command(fd, fd, v_tangent, L, Omega_bar, gains)(4), 10.0, 1e-12);
}

TEST(OpSpaceLaw, PostureAccelerationFollowsTheory) {
  VecN q = VecN::Zero(), qd = VecN::Zero(), q0 = VecN::Zero(), qd_ref = VecN::Zero(), qdd_ref = VecN::Zero();
  VecN kp = VecN::Constant(25.0), kv = VecN::Constant(10.0);
  kp(0) = kp(1) = 0.0;  // base x, y: no posture stiffness
  q(0) = 3.0;           // base far from anything: no pull
  q0(4) = 0.1;
  qd(1) = 0.2;
  qd_ref(1) = 0.3;  // hand moving at 0.3 m/s in y
  qdd_ref(1) = 0.05;
  VecN phi0;
  posture_acceleration(q, qd, q0, qd_ref, qdd_ref, kp, kv, phi0);
  EXPECT_EQ(phi0(0), 0.0);
  EXPECT_NEAR(phi0(1), 0.05 + 10.0 * 0.1, 1e-15);
  EXPECT_NEAR(phi0(4), 25.0 * 0.1, 1e-15);
}

TEST(WrenchFilter, FirstOrderStepResponse) {
  const double dt = 1e-3, fc = 30.0;
  WrenchFilter filt(fc, dt);
  Vec6 step = Vec6::Ones();
  const int k63 = static_cast<int>(std::lround(1.0 / (2.0 * M_PI * fc) / dt));  // one time constant
  for (int i = 0; i < k63; ++i) filt.update(step);
  EXPECT_NEAR(filt.value()(0), 1.0 - std::exp(-k63 * dt * 2.0 * M_PI * fc), 1e-12);
  EXPECT_NEAR(filt.value()(0), 0.63, 0.03);
  WrenchFilter pass(0.0, dt);
  EXPECT_EQ(pass.update(step)(5), 1.0);
}

}  // namespace
}  // namespace tandem::control
