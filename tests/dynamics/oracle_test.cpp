// A, b, g, τ, J and J̇q̇ against Orocos KDL and MuJoCo on 1000 random states
// per robot (issue 3). KDL's chain is built from the urdfdom parse, not from
// tandem's Model, so a model-builder bug shows up here.
#include <gtest/gtest.h>

#include <cstdio>

#include "dynamics/crba.hpp"
#include "dynamics/jacobian.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/urdf/urdf_model.hpp"
#include "tests/dynamics/oracle/oracle.hpp"
#include "tests/dynamics/support.hpp"

namespace tandem::dynamics {
namespace {

using testing::rel;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Robot {
  const char* file;
  const char* tip;
};
const Robot kRobots[] = {{"puma560.urdf", "flange"}, {"xr4000_puma560.urdf", "tool"}};
constexpr int kSamples = 1000;

class Oracle : public ::testing::TestWithParam<Robot> {};

TEST_P(Oracle, MatchesKdl) {
  const std::string path = testing::robot_path(GetParam().file);
  const Model model = load_urdf_model(path);  // KDL has no armature: compare with 0
  Workspace ws(model);
  oracle::KdlOracle kdl(path, GetParam().tip);
  ASSERT_EQ(kdl.dof(), model.n);
  for (int i = 0; i < model.n; ++i)
    ASSERT_EQ(kdl.joint_names()[static_cast<std::size_t>(i)], model.joint_names[static_cast<std::size_t>(i)]);
  const OpFrame frame = model.frame(GetParam().tip);
  testing::StateSampler s(model, 11);
  const int n = model.n;
  double worst[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
    RowMat A(n, n), J(6, n);
    Eigen::VectorXd c(n), g(n), tau(n), jd(6);
    kdl.mass_matrix(q.data(), A.data());
    kdl.coriolis(q.data(), qd.data(), c.data());
    kdl.gravity(q.data(), g.data());
    kdl.inverse_dynamics(q.data(), qd.data(), qdd.data(), tau.data());
    kdl.jacobian(q.data(), J.data());
    kdl.jdot_qdot(q.data(), qd.data(), jd.data());
    ASSERT_EQ(crba(model, ws, q), Status::kOk);
    const double e_A = rel(ws.A, A);
    ASSERT_EQ(bias_and_gravity(model, ws, q, qd), Status::kOk);
    const double e_b = rel(ws.b, c), e_g = rel(ws.g, g);
    ASSERT_EQ(rnea(model, ws, q, qd, qdd), Status::kOk);
    const double e_t = rel(ws.tau, tau);
    ASSERT_EQ(frame_jacobian(model, ws, frame, q), Status::kOk);
    const double e_J = rel(ws.J, J);
    ASSERT_EQ(frame_jdot_qdot(model, ws, frame, q, qd), Status::kOk);
    const double e_jd = rel(ws.Jdot_qdot, jd);
    const double e[6] = {e_A, e_b, e_g, e_t, e_J, e_jd};
    for (int i = 0; i < 6; ++i) worst[i] = std::max(worst[i], e[i]);
  }
  const char* names[6] = {"A", "b", "g", "tau", "J", "Jdot_qdot"};
  for (int i = 0; i < 6; ++i) {
    std::printf("%s: worst rel error vs KDL %-10s %.2e\n", GetParam().file, names[i], worst[i]);
    EXPECT_LE(worst[i], 1e-11) << names[i] << " vs KDL";
  }
}

TEST_P(Oracle, MatchesMujocoWithArmature) {
  const std::string path = testing::robot_path(GetParam().file);
  const Model probe = load_urdf_model(path);
  const std::vector<double> arm = testing::theory_armature(probe.n);
  ModelOptions opt;
  opt.armature = arm;
  const Model model = load_urdf_model(path, opt);
  Workspace ws(model);
  oracle::MujocoOracle mj(path, GetParam().tip, model.joint_names);
  mj.set_armature(arm.data());
  const OpFrame frame = model.frame(GetParam().tip);
  testing::StateSampler s(model, 12);
  const int n = model.n;
  double worst[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
    RowMat A(n, n), J(6, n);
    Eigen::VectorXd bg(n), g(n), jd(6);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    mj.mass_matrix(q.data(), A.data());
    mj.bias(q.data(), qd.data(), bg.data());
    mj.bias(q.data(), zero.data(), g.data());  // q̇ = 0: gravity alone
    mj.jacobian(q.data(), J.data());
    mj.jdot_qdot(q.data(), qd.data(), jd.data());
    ASSERT_EQ(crba(model, ws, q), Status::kOk);
    const double e_A = rel(ws.A, A);
    ASSERT_EQ(bias_and_gravity(model, ws, q, qd), Status::kOk);
    const double e_b = rel(ws.bg, bg), e_g = rel(ws.g, g);
    ASSERT_EQ(rnea(model, ws, q, qd, qdd), Status::kOk);
    const Eigen::VectorXd tau_mj = A * qdd + bg;
    const double e_t = rel(ws.tau, tau_mj);
    ASSERT_EQ(frame_jacobian(model, ws, frame, q), Status::kOk);
    const double e_J = rel(ws.J, J);
    ASSERT_EQ(frame_jdot_qdot(model, ws, frame, q, qd), Status::kOk);
    const double e_jd = rel(ws.Jdot_qdot, jd);
    const double e[6] = {e_A, e_b, e_g, e_t, e_J, e_jd};
    for (int i = 0; i < 6; ++i) worst[i] = std::max(worst[i], e[i]);
  }
  const char* names[6] = {"A", "b+g", "g", "tau", "J", "Jdot_qdot"};
  // MuJoCo re-expresses each inertia in principal axes (~1e-10..1e-9 rel).
  for (int i = 0; i < 6; ++i) {
    std::printf("%s: worst rel error vs MuJoCo %-10s %.2e\n", GetParam().file, names[i], worst[i]);
    EXPECT_LE(worst[i], 1e-7) << names[i] << " vs MuJoCo";
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Oracle, ::testing::ValuesIn(kRobots),
                         [](const ::testing::TestParamInfo<Robot>& pinfo) {
                           const std::string f = pinfo.param.file;
                           return f.substr(0, f.find('.'));
                         });

}  // namespace
}  // namespace tandem::dynamics
