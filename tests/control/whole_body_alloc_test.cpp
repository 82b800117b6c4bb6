// The whole-body controller's update() runs inside the 1 kHz thread: after
// construction it must not allocate (STYLE.md anti-pattern 2). Counted by
// replacing the global allocation functions in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <numbers>

#include "control/whole_body_controller.hpp"
#include "dynamics/urdf/urdf_model.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace tandem::control {
namespace {

TEST(WholeBodyController, UpdateDoesNotAllocate) {
  dynamics::ModelOptions opt;
  opt.armature = {0.0, 0.0, 0.0, 0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941};
  const dynamics::Model model = dynamics::load_urdf_model("config/robots/xr4000_puma560.urdf", opt);
  ControllerConfig c;
  c.q_nominal = VecX::Zero(9);
  c.q_nominal(4) = std::numbers::pi / 4;
  c.q_nominal(5) = -std::numbers::pi;
  c.q_nominal(7) = std::numbers::pi / 4;
  c.posture_kp = VecX::Constant(9, 25.0);
  c.posture_kv = VecX::Constant(9, 10.0);
  c.limits.q_min = Eigen::VectorXd::Constant(9, -10.0);
  c.limits.q_max = Eigen::VectorXd::Constant(9, 10.0);
  c.limits.qd_max = Eigen::VectorXd::Constant(9, 5.0);
  c.limits.tau_max = Eigen::VectorXd::Constant(9, 100.0);
  c.ee = model.frame("tool");
  c.sensor = model.frame("ft_sensor");
  c.wrist = model.frame("link6");
  WholeBodyController ctl(model, c);
  RobotState s;
  s.q = c.q_nominal;
  s.qd = VecX::Constant(9, 0.1);
  s.wrench_valid = true;
  s.wrench_sensor << 0.1, 0.2, 0.3, 1.0, 2.0, 3.0;
  TaskTarget target;
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(9);
  Mat3 R = Mat3::Identity();
  Vec6 axes = Vec6::Ones();
  axes(5) = 0.0;
  Vec6 fd = Vec6::Zero();
  fd(5) = 10.0;

  const long before = g_allocations.load();
  double sig_all = 0.0, sig_arm = 0.0;
  for (int k = 0; k < 100; ++k) {
    if (k == 50) ctl.set_force_task(R, axes, fd);
    s.q(3) += 1e-3;
    ASSERT_EQ(ctl.update(s, target, tau), dynamics::Status::kOk);
    ctl.sigma_w(Vec6::Unit(4), sig_all, sig_arm);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_LE(sig_all, sig_arm * (1.0 + 1e-9));  // THEORY 5 along world y
  EXPECT_GT(sig_all, 0.0);
}

}  // namespace
}  // namespace tandem::control
