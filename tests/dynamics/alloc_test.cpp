// No heap allocation inside any dynamics algorithm after Workspace
// construction (STYLE.md anti-pattern 2, THEORY.md 10 test 27): global
// operator new/delete are replaced in this binary and counted. Eigen's dynamic
// storage calls std::malloc directly, so malloc is counted too: through the
// sanitizer allocator hooks under ASan, by wrapping glibc's __libc_malloc otherwise.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "dynamics/crba.hpp"
#include "dynamics/jacobian.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/lambda_inv_recursive.hpp"
#include "dynamics/op_space.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/sigma.hpp"
#include "dynamics/urdf/urdf_model.hpp"
#include "tests/dynamics/support.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<long> g_mallocs{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// From the sanitizer runtime (its header is not installed on Debian).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
}
void on_free(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* malloc(std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) {
  __libc_free(p);
}
}
namespace {
const int g_hooks_installed = 1;
}  // namespace
#endif

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;  // counted again as a malloc: fine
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

namespace tandem::dynamics {
namespace {

TEST(Allocation, CounterSeesAnAllocation) {
  // The guard itself works: a VectorXd of runtime size mallocs, a std::vector news.
  ASSERT_EQ(g_hooks_installed, 1);
  const long m0 = g_mallocs.load();
  const Eigen::VectorXd v = Eigen::VectorXd::Ones(100);
  EXPECT_GT(g_mallocs.load(), m0);
  const long n0 = g_allocations.load();
  const std::vector<double> x(100, 1.0);
  EXPECT_GT(g_allocations.load(), n0);
  EXPECT_EQ(v.size(), static_cast<Eigen::Index>(x.size()));
}

TEST(Allocation, NoAlgorithmAllocatesAfterWorkspaceConstruction) {
  for (const char* file : {"puma560.urdf", "xr4000_puma560.urdf"}) {
    const std::string path = testing::robot_path(file);
    ModelOptions opt;
    opt.armature = testing::theory_armature(load_urdf_model(path).n);
    const Model model = load_urdf_model(path, opt);
    Workspace ws(model);
    const OpFrame frame = model.frame(model.n == 9 ? "tool" : "flange");
    testing::StateSampler s(model, 41);
    const Eigen::VectorXd q = s.q(), qd = s.qd(), qdd = s.qdd();
    VecT w(6);
    w << 1, 0, 0, 0, 1, 1;
    const long before = g_allocations.load(), mallocs_before = g_mallocs.load();
    bool ok = true;
    double sink = 0;
    for (int k = 0; k < 10; ++k) {
      ok = ok && forward_kinematics(model, ws, q) == Status::kOk;
      ok = ok && rnea(model, ws, q, qd, qdd) == Status::kOk;
      ok = ok && bias_and_gravity(model, ws, q, qd) == Status::kOk;
      ok = ok && gravity_forces(model, ws, q) == Status::kOk;
      ok = ok && crba(model, ws, q) == Status::kOk;
      ok = ok && frame_jacobian(model, ws, frame, q) == Status::kOk;
      ok = ok && frame_jdot_qdot(model, ws, frame, q, qd) == Status::kOk;
      ok = ok && operational_space(model, ws, frame, q, qd, Task::kPosition) == Status::kOk;
      ok = ok && operational_space(model, ws, frame, q, qd, Task::kPose) == Status::kOk;
      ok = ok && arm_inverse_inertia(model, ws, model.n - 6) == Status::kOk;
      ok = ok && lambda_inv_recursive(model, ws, frame, q) == Status::kOk;
      sink += sigma_w(ws.task.M_scaled, w) + sigma_w(ws.arm.M_scaled, w) + frame_pose(ws, frame).p.x();
    }
    const long during = g_allocations.load() - before;
    const long mallocs = g_mallocs.load() - mallocs_before;
    EXPECT_EQ(mallocs, 0) << file << ": malloc calls inside the algorithms";
    EXPECT_TRUE(ok) << file;
    EXPECT_TRUE(std::isfinite(sink));
    EXPECT_EQ(during, 0) << file << ": heap allocations inside the algorithms";
  }
}

}  // namespace
}  // namespace tandem::dynamics
