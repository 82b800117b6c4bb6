// Everything a control cycle calls in the cooperation library allocates
// nothing (STYLE.md 7 and anti-pattern 2; THEORY.md 10 test 27): the
// transfers, ζ, the object terms, the augmented object, the linkage's
// world blocks, distribute/decompose, the per-robot shares, the object
// estimates and both laws (per grasp and centralized). Counted by the
// project's allocation guard (tandem::rt_guard: operator new and malloc & co.).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

#include "cooperation/augmented_object.hpp"
#include "cooperation/centralized_law.hpp"
#include "cooperation/decentralized_share.hpp"
#include "cooperation/grasp_law.hpp"
#include "cooperation/grasp_transfer.hpp"
#include "cooperation/object_estimate.hpp"
#include "cooperation/object_model.hpp"
#include "cooperation/virtual_linkage.hpp"
#include "rt/guard.hpp"

namespace tandem::cooperation {
namespace {

// Keeps the optimizer from removing what the loop computes.
volatile double g_sink = 0.0;
const void* volatile g_ptr = nullptr;

TEST(CooperationAllocation, CounterSeesAnAllocation) {
  const rt::GuardCounts before = rt::thread_guard_counts();
  const Eigen::MatrixXd m = Eigen::MatrixXd::Ones(18, 18);
  g_ptr = m.data();
  EXPECT_GT((rt::thread_guard_counts() - before).allocations, 0u);
}

template <std::size_t N>
void cycle_allocates_nothing(const std::array<Vec3, N>& r_O) {
  constexpr int n = static_cast<int>(N);
  const VirtualLinkage linkage(r_O);
  const ObjectModel object(4.0, Vec3(0.02, 0.0, -0.05), Vec3(0.1, 0.2, 0.25).asDiagonal());
  std::vector<DecentralizedShare> shares;
  for (int i = 0; i < n; ++i) {
    shares.emplace_back(linkage, object, i,
                        ShareOptions{i % 2 == 0 ? ShareForm::kLinkage : ShareForm::kSymmetric, 0.0});
  }
  std::array<OperationalTerms, N> robots;
  for (auto& robot : robots) {
    robot.Lambda = 20.0 * Mat6::Identity();
    robot.mu.setConstant(0.5);
    robot.p.setConstant(3.0);
  }
  std::array<Vec3, N> r_W;
  ShareOutput out;
  VecStack w;
  Vec6 w_res;
  VecInternal w_int(linkage.internal_size());
  w_int.setConstant(2.0);
  std::vector<GraspLaw> laws;
  std::array<Mat3, N> R_O_G;
  for (int i = 0; i < n; ++i) {
    R_O_G[static_cast<std::size_t>(i)] = Eigen::AngleAxisd(0.5 * i, Vec3::UnitZ()).toRotationMatrix();
    laws.emplace_back(linkage, object, i, R_O_G[static_cast<std::size_t>(i)], TeamGains{});
  }
  const CentralizedLaw central(linkage, object, R_O_G, TeamGains{});
  TeamTarget target;
  target.w_int_d = w_int;
  std::array<GraspInput, N> inputs;
  GraspCommand command;
  CentralizedOutput central_out;
  double acc = 0.0;

  const rt::GuardCounts before = rt::thread_guard_counts();
  for (int k = 0; k < 200; ++k) {
    const Mat3 R = Eigen::AngleAxisd(1e-3 * k, Vec3(0.0, 0.6, 0.8)).toRotationMatrix();
    const Vec3 omega(0.1, -0.2, 0.3 + 1e-3 * k);
    Vec6 fstar_O;
    fstar_O << 0.1, 0.2, 0.3, 1.0, 2.0, 3.0 + 1e-3 * k;
    for (int i = 0; i < n; ++i) r_W[static_cast<std::size_t>(i)] = linkage.grasp_point(i, R);
    // 7.1
    const Vec3& r = r_W[0];
    acc += twist_to_grasp(r, fstar_O).sum() + twist_to_object(r, fstar_O).sum() +
           wrench_to_object(r, fstar_O).sum() + wrench_to_grasp(r, fstar_O).sum() + transfer_matrix(r).sum() +
           transfer_matrix_inverse(r).sum() + zeta(r, omega).sum() +
           acceleration_to_grasp(r, omega, fstar_O).sum();
    // 7.2, 7.3
    const OperationalTerms load = object.terms(R, omega);
    acc += load.wrench(fstar_O).sum() + object.inertia(R).sum() + object.bias(R, omega).sum() +
           object.gravity(R).sum();
    const OperationalTerms aug = augmented_object(load, robots, r_W, omega);
    acc += aug.wrench(fstar_O).sum();
    // 7.4
    for (int i = 0; i < n; ++i) {
      acc += linkage.resultant_block(i, R).sum() + linkage.internal_block(i, R).sum() +
             linkage.grasp_wrench(i, R, fstar_O, w_int).sum();
    }
    linkage.distribute(R, fstar_O, w_int, w);
    linkage.decompose(R, w, w_res, w_int);
    acc += w.sum() + w_res.sum() +
           static_cast<double>(linkage.internal_name(k % linkage.internal_size()).size());
    // 7.6
    for (int i = 0; i < n; ++i) {
      const Mat6 S =
          i == 0 ? linkage.resultant_block(i, R) : symmetric_share(r_W[static_cast<std::size_t>(i)], 0.5);
      acc +=
          grasp_share(robots[static_cast<std::size_t>(i)], load, S, r_W[static_cast<std::size_t>(i)], omega)
              .Lambda.sum();
      acc += load_share(S, load, fstar_O).sum();
      shares[static_cast<std::size_t>(i)].update(R, omega, robots[static_cast<std::size_t>(i)], fstar_O,
                                                 w_res, w_int, out);
      acc += out.f_motion.sum() + out.f_load.sum() + out.f_d.sum();
    }
    // 7.5, 7.6: the laws on grasp states of one object.
    ObjectEstimate object_state;
    object_state.R_W_O = R;
    object_state.twist_O << omega, fstar_O.tail<3>();
    for (int i = 0; i < n; ++i) {
      GraspInput& in = inputs[static_cast<std::size_t>(i)];
      in.robot = robots[static_cast<std::size_t>(i)];
      grasp_from_object(laws[static_cast<std::size_t>(i)].frame(), object_state, in.R_W_G, in.p_W_G_m);
      in.twist_G = twist_to_grasp(r_W[static_cast<std::size_t>(i)], object_state.twist_O);
      laws[static_cast<std::size_t>(i)].update(target, in, command);
      acc += command.f.sum();
    }
    central.update(target, inputs, central_out);
    acc += central_out.F[0].sum() + central_out.F_O.sum() +
           mean_estimate(std::span<const ObjectEstimate>(&command.object, 1)).p_W_O_m.sum();
  }
  const rt::GuardCounts used = rt::thread_guard_counts() - before;
  g_sink = acc;
  EXPECT_EQ(used.allocations, 0u) << "N = " << n;
  EXPECT_EQ(used.frees, 0u) << "N = " << n;
  EXPECT_TRUE(std::isfinite(acc));
}

TEST(CooperationAllocation, CyclePathAllocatesNothingTwoGrasps) {
  cycle_allocates_nothing<2>({Vec3(-0.4, 0.0, 0.1), Vec3(0.4, 0.05, 0.1)});
}

TEST(CooperationAllocation, CyclePathAllocatesNothingThreeGrasps) {
  cycle_allocates_nothing<3>({Vec3(-0.4, -0.3, 0.0), Vec3(0.4, -0.3, 0.0), Vec3(0.0, 0.4, 0.05)});
}

}  // namespace
}  // namespace tandem::cooperation
