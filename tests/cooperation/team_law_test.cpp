// THEORY.md 7.5, 7.6 and oracle test 24 on the whole laws: the object as one
// robot infers it from its own grasp, the centralized baseline, and each
// robot's decentralized grasp law. With states that agree with the rigid
// grasps, every robot's decentralized f_i (motion, load share, desired
// contact/internal wrench and the force loop on its own sensed wrench) is
// the centralized F_i, robot for robot (1e-9 rel), not only in the sum.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <iostream>
#include <vector>

#include "cooperation/centralized_law.hpp"
#include "cooperation/cooperation_error.hpp"
#include "cooperation/grasp_law.hpp"
#include "cooperation/grasp_transfer.hpp"
#include "cooperation/object_estimate.hpp"
#include "tests/cooperation/support.hpp"

namespace tandem::cooperation {
namespace {

using testing::Random;
using testing::rel;

constexpr double kTol = 1e-9;  // THEORY.md 10, test 24

ObjectEstimate random_object(Random& rnd) {
  ObjectEstimate o;
  o.R_W_O = rnd.rotation();
  o.p_W_O_m = rnd.vec3(3.0);
  o.twist_O << rnd.vec3(1.5), rnd.vec3(0.8);
  return o;
}

GraspInput consistent_input(const GraspFrame& g, const ObjectEstimate& object) {
  GraspInput in;
  grasp_from_object(g, object, in.R_W_G, in.p_W_G_m);
  in.twist_G = twist_to_grasp(object.R_W_O * g.r_O_m, object.twist_O);
  return in;
}

TEST(ObjectEstimate, EveryGraspInfersTheSameObject) {
  Random rnd(901);
  double worst = 0.0;
  for (int s = 0; s < 200; ++s) {
    const ObjectEstimate truth = random_object(rnd);
    std::vector<ObjectEstimate> seen;
    for (const Vec3& r : rnd.grasp_points(3)) {
      const GraspFrame g{r, rnd.rotation()};
      const GraspInput in = consistent_input(g, truth);
      const ObjectEstimate o = object_from_grasp(g, in.R_W_G, in.p_W_G_m, in.twist_G);
      worst = std::max({worst, rel(o.R_W_O, truth.R_W_O), rel(o.p_W_O_m, truth.p_W_O_m),
                        rel(o.twist_O, truth.twist_O), rel(o.r_m, Vec3(truth.R_W_O * r))});
      seen.push_back(o);
    }
    const ObjectEstimate m = mean_estimate(seen);
    worst = std::max(
        {worst, rel(m.R_W_O, truth.R_W_O), rel(m.p_W_O_m, truth.p_W_O_m), rel(m.twist_O, truth.twist_O)});
  }
  std::cout << "worst rel of the object inferred from a grasp (and of their mean): " << worst << "\n";
  EXPECT_LE(worst, 1e-12);
}

TEST(ObjectEstimate, MeanOfSymmetricErrorsIsTheTruth) {
  // Two inferences turned ±δ about one axis and shifted ±d: the quaternion
  // mean is exact for them (q e^{±δ/2} sums to 2 cos(δ/2) q).
  Random rnd(902);
  for (int s = 0; s < 50; ++s) {
    const ObjectEstimate truth = random_object(rnd);
    const Vec3 axis = rnd.vec3(1.0).normalized(), d = rnd.vec3(0.01);
    const double delta = rnd.uniform(0.001, 0.3);
    std::array<ObjectEstimate, 2> seen{truth, truth};
    seen[0].R_W_O = truth.R_W_O * Eigen::AngleAxisd(delta, axis).toRotationMatrix();
    seen[1].R_W_O = truth.R_W_O * Eigen::AngleAxisd(-delta, axis).toRotationMatrix();
    seen[0].p_W_O_m += d;
    seen[1].p_W_O_m -= d;
    // −q is the same rotation: the mean must not care.
    const ObjectEstimate m = mean_estimate(seen);
    EXPECT_LE(rel(m.R_W_O, truth.R_W_O), 1e-12) << "sample " << s;
    EXPECT_LE(rel(m.p_W_O_m, truth.p_W_O_m), 1e-12) << "sample " << s;
  }
}

struct TeamCase {
  std::vector<Vec3> r_O;
  std::vector<Mat3> R_O_G;
  ObjectEstimate object;
  std::vector<GraspInput> in;
  TeamTarget target;
};

TeamCase random_team(Random& rnd, int n) {
  TeamCase c;
  c.r_O = rnd.grasp_points(n);
  c.object = random_object(rnd);
  for (int i = 0; i < n; ++i) {
    c.R_O_G.push_back(rnd.rotation());
    GraspInput in =
        consistent_input(GraspFrame{c.r_O[static_cast<std::size_t>(i)], c.R_O_G.back()}, c.object);
    in.robot = {rnd.spd6(), rnd.vec6(20.0), rnd.vec6(200.0)};
    in.f_sensed = rnd.vec6(50.0);
    c.in.push_back(in);
  }
  c.target.object.R_world =
      c.object.R_W_O * Eigen::AngleAxisd(0.05, rnd.vec3(1.0).normalized()).toRotationMatrix();
  c.target.object.p_world_m = c.object.p_W_O_m + rnd.vec3(0.02);
  c.target.object.xdot = rnd.vec6(0.5);
  c.target.object.xddot = rnd.vec6(2.0);
  c.target.w_c_d = rnd.vec6(20.0);
  c.target.w_int_d = VecInternal::NullaryExpr(6 * n - 6, [&] { return rnd.uniform(-20.0, 20.0); });
  return c;
}

Mat3 box_inertia(double m, const Vec3& sides) {
  const Vec3 s2 = sides.cwiseProduct(sides);
  return (m / 12.0 * Vec3(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y())).asDiagonal();
}

TEST(TeamLaws, Oracle24EveryRobotsDecentralizedWrenchIsTheCentralizedOne) {
  Random rnd(903);
  const ObjectModel object(4.0, Vec3(0.05, -0.02, 0.03), box_inertia(4.0, Vec3(0.6, 0.4, 0.3)));
  TeamGains gains;
  gains.kf = 0.15;
  double worst = 0.0, worst_sum = 0.0, worst_fstar = 0.0;
  for (int s = 0; s < 200; ++s) {
    const int n = 2 + s % 2;
    const TeamCase c = random_team(rnd, n);
    const VirtualLinkage linkage(c.r_O);
    const CentralizedLaw central(linkage, object, c.R_O_G, gains);
    CentralizedOutput co;
    central.update(c.target, c.in, co);
    Vec6 sum_motion = Vec6::Zero();
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const GraspLaw law(linkage, object, i, c.R_O_G[k], gains);  // knows nothing of the others' states
      GraspCommand d;
      law.update(c.target, c.in[k], d);
      worst = std::max(worst, rel(d.f, co.F[k]));
      worst_fstar = std::max(worst_fstar, rel(d.fstar_O, co.fstar_O));
      EXPECT_LE(rel(d.f, co.F[k]), kTol) << "sample " << s << " robot " << i;
      EXPECT_LE(rel(d.share.f_load, co.f_load[k]), kTol);
      EXPECT_LE(rel(d.share.f_d, co.w_d[k]), kTol);
      sum_motion += wrench_to_object(d.object.r_m, d.share.f_motion);
    }
    // The motion parts add up to the augmented object's wrench (THEORY.md 10, test 24).
    worst_sum = std::max(worst_sum, rel(sum_motion, co.F_O));
    EXPECT_LE(rel(sum_motion, co.F_O), kTol) << "sample " << s;
  }
  std::cout << "worst rel: f_i vs F_i " << worst << ", f*_O " << worst_fstar << ", Σ T_iᵀ f_motion,i vs F_O "
            << worst_sum << "\n";
}

TEST(TeamLaws, ForceLoopCorrectsOnlyWhatTheSensorSeesBeyondTheLoadShare) {
  Random rnd(904);
  const ObjectModel object(6.0, Vec3::Zero(), box_inertia(6.0, Vec3(0.8, 0.5, 0.1)));
  TeamGains gains;
  gains.kf = 0.1;
  for (int s = 0; s < 50; ++s) {
    TeamCase c = random_team(rnd, 3);
    const VirtualLinkage linkage(c.r_O);
    const GraspLaw law(linkage, object, 1, c.R_O_G[1], gains);
    GraspCommand d;
    law.update(c.target, c.in[1], d);
    // The sensor feels exactly the load share plus the desired wrench: no correction.
    c.in[1].f_sensed = d.share.f_load + d.share.f_d;
    law.update(c.target, c.in[1], d);
    EXPECT_LE(rel(d.f_force, d.share.f_d), 1e-12);
    // 5 N·m / 5 N more than that: K_f of it is taken off.
    const Vec6 extra = rnd.vec6(5.0);
    c.in[1].f_sensed += extra;
    law.update(c.target, c.in[1], d);
    EXPECT_LE(rel(d.f_force, Vec6(d.share.f_d - gains.kf * extra)), 1e-12);
    EXPECT_LE(rel(d.f, Vec6(d.share.f_motion + d.f_force)), 1e-15);
  }
}

TEST(TeamLaws, AnObjectBehindItsTargetIsPushedTowardsIt) {
  // At rest, no contact, no internal force: the team's resultant is the
  // gravity load, plus K_p Λ e towards the target when the object lags.
  const ObjectModel object(4.0, Vec3::Zero(), box_inertia(4.0, Vec3(0.6, 0.4, 0.3)));
  const std::vector<Vec3> r_O{Vec3(-0.3, 0.0, 0.0), Vec3(0.3, 0.0, 0.0)};
  const VirtualLinkage linkage(r_O);
  const std::vector<Mat3> R_O_G{Mat3::Identity(), Mat3::Identity()};
  TeamGains gains;
  gains.kf = 0.0;  // the sensors read nothing here; the force loop is another test's
  const CentralizedLaw central(linkage, object, R_O_G, gains);
  TeamTarget target;
  target.w_int_d = VecInternal::Zero(6);
  ObjectEstimate object_state;
  std::vector<GraspInput> in;
  for (int i = 0; i < 2; ++i) {
    in.push_back(consistent_input(central.frame(i), object_state));
    in.back().robot.Lambda = 10.0 * Mat6::Identity();
  }
  CentralizedOutput at_target, behind;
  central.update(target, in, at_target);
  target.object.p_world_m = Vec3(0.01, 0.0, 0.0);  // 1 cm ahead in x
  central.update(target, in, behind);
  Vec6 sum0 = Vec6::Zero(), sum1 = Vec6::Zero();
  for (int i = 0; i < 2; ++i) {
    sum0 += wrench_to_object(linkage.grasp_point(i), at_target.F[static_cast<std::size_t>(i)]);
    sum1 += wrench_to_object(linkage.grasp_point(i), behind.F[static_cast<std::size_t>(i)]);
  }
  // At the target: the team holds the object's weight (and the robots' own gravity p_i = 0 here).
  EXPECT_NEAR(sum0(5), 4.0 * 9.81, 1e-9);
  EXPECT_NEAR(sum0(3), 0.0, 1e-9);
  // 1 cm behind: K_p (400 s⁻²) × Λ_⊕ in x (4 kg + 2 × 10 kg) × 0.01 m = 96 N towards the target.
  EXPECT_NEAR(sum1(3) - sum0(3), 400.0 * 24.0 * 0.01, 1e-9);
}

TEST(TeamLaws, ATargetWithoutInternalComponentsAsksForNone) {
  // A default TeamTarget has no internal components: the laws take it as
  // zero internal force instead of a wrong-sized product on the cycle path.
  Random rnd(905);
  const ObjectModel object(4.0, Vec3::Zero(), box_inertia(4.0, Vec3(0.6, 0.4, 0.3)));
  TeamCase c = random_team(rnd, 3);
  const VirtualLinkage linkage(c.r_O);
  const GraspLaw law(linkage, object, 2, c.R_O_G[2], TeamGains{});
  const CentralizedLaw central(linkage, object, c.R_O_G, TeamGains{});
  c.target.w_int_d = VecInternal::Zero(12);
  GraspCommand zero, empty;
  CentralizedOutput zero_c, empty_c;
  law.update(c.target, c.in[2], zero);
  central.update(c.target, c.in, zero_c);
  c.target.w_int_d.resize(0);
  law.update(c.target, c.in[2], empty);
  central.update(c.target, c.in, empty_c);
  EXPECT_EQ(empty.f, zero.f);
  EXPECT_EQ(empty_c.F[2], zero_c.F[2]);
}

TEST(TeamLaws, RefuseBadGeometryAndGains) {
  const ObjectModel object(4.0, Vec3::Zero(), box_inertia(4.0, Vec3(0.6, 0.4, 0.3)));
  const std::vector<Vec3> r_O{Vec3(-0.3, 0.0, 0.0), Vec3(0.3, 0.0, 0.0)};
  const VirtualLinkage linkage(r_O);
  const auto message = [&](auto&& make) -> std::string {
    try {
      make();
    } catch (const CooperationError& e) {
      return e.what();
    }
    return "(nothing thrown)";
  };
  const Mat3 not_rotation = 2.0 * Mat3::Identity();
  const Mat3 mirror = Vec3(1.0, 1.0, -1.0).asDiagonal();
  EXPECT_NE(
      message([&] { GraspLaw(linkage, object, 0, not_rotation, TeamGains{}); }).find("grasp 0's orientation"),
      std::string::npos);
  EXPECT_NE(message([&] { GraspLaw(linkage, object, 1, mirror, TeamGains{}); }).find("not a rotation"),
            std::string::npos);
  TeamGains bad;
  bad.kf = -0.1;
  EXPECT_NE(message([&] { GraspLaw(linkage, object, 0, Mat3::Identity(), bad); }).find("K_f"),
            std::string::npos);
  bad = TeamGains{};
  bad.object.kv_1_s(2) = std::nan("");
  EXPECT_NE(message([&] { GraspLaw(linkage, object, 0, Mat3::Identity(), bad); }).find("K_v"),
            std::string::npos);
  EXPECT_NE(
      message([&] { GraspLaw(linkage, object, 2, Mat3::Identity(), TeamGains{}); }).find("grasp index 2"),
      std::string::npos);
  const std::vector<Mat3> one{Mat3::Identity()};
  EXPECT_NE(message([&] { CentralizedLaw(linkage, object, one, TeamGains{}); }).find("got 1 for 2 grasps"),
            std::string::npos);
}

}  // namespace
}  // namespace tandem::cooperation
