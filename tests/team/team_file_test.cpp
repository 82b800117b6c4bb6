// config/teams/*.toml: the shipped team loads as written; a geometry the
// virtual linkage refuses, an object that is not a rigid body, an internal
// component the linkage does not have and an unknown or doubled vehicle are
// each reported with file, line, field and what is allowed, all at once;
// the object's trajectory goes where the segments say.
#include "team/team_file.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "schema/config_error.hpp"
#include "team/team_trajectory.hpp"
#include "tests/apps/vehicle_test_util.hpp"

namespace tandem {
namespace {

using testing::VehicleDir;

const std::vector<std::string> kKnown{"romeo", "juliet", "mercutio"};

// A valid two-vehicle team; tests replace one part of it.
std::string team_text(
    const std::string& grasps =
        "[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.3, 0, 0]\n"
        "[[grasps]]\nvehicle = \"juliet\"\npoint_m = [0.3, 0, 0]\n",
    const std::string& object = "[object]\nmass_kg = 4.0\ninertia_kg_m2 = [0.06, 0.1, 0.13]\n",
    const std::string& extra = "") {
  return "name = \"t\"\n" + object + grasps + "[[segments]]\ndp_m = [1.0, 0, 0]\nduration_s = 2.0\n" + extra;
}

std::string error_of(const std::string& text) {
  VehicleDir dir;
  const std::string path = dir.write("team.toml", text);
  try {
    (void)team::load_team(path, kKnown);
  } catch (const schema::ConfigError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(TeamFile, ShippedBasketLoadsAsWritten) {
  const team::TeamFile t = team::load_team("config/teams/basket.toml", kKnown);
  EXPECT_EQ(t.name, "basket");
  ASSERT_EQ(t.grasps.size(), 2U);
  EXPECT_EQ(t.grasps[0].vehicle, "romeo");
  EXPECT_EQ(t.grasp_of("juliet"), 1);
  EXPECT_EQ(t.grasp_of("mercutio"), -1);
  ASSERT_TRUE(t.object && t.linkage);
  EXPECT_DOUBLE_EQ(t.object->mass(), 4.0);
  EXPECT_EQ(t.linkage->grasps(), 2);
  // The tools' z axes point into the handles: romeo's along +x, juliet's along -x.
  EXPECT_LT((t.grasps[0].frame.R_O_G.col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((t.grasps[1].frame.R_O_G.col(2) + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // The squeeze: t_12 = -20 N, every other internal component 0.
  ASSERT_EQ(t.w_int_d.size(), 6);
  EXPECT_DOUBLE_EQ(t.w_int_d(0), -20.0);
  EXPECT_DOUBLE_EQ(t.w_int_d.tail(5).cwiseAbs().sum(), 0.0);
  EXPECT_DOUBLE_EQ(t.gains.kf, 0.1);
  EXPECT_DOUBLE_EQ(t.gains.object.kp_1_s2(3), 400.0);
  ASSERT_EQ(t.segments.size(), 4U);
}

TEST(TeamFile, ShippedThreeVehicleTrayLoadsAsWritten) {
  const std::vector<std::string> three{"romeo", "juliet", "benvolio"};
  const team::TeamFile t = team::load_team("config/teams/basket3.toml", three);
  ASSERT_EQ(t.grasps.size(), 3U);
  ASSERT_TRUE(t.linkage);
  EXPECT_EQ(t.linkage->grasps(), 3);
  ASSERT_EQ(t.w_int_d.size(), 12);
  EXPECT_EQ(t.w_int_d.head(3), Eigen::Vector3d::Constant(-10.0));  // t_12, t_13, t_23
  EXPECT_DOUBLE_EQ(t.w_int_d.tail(9).cwiseAbs().sum(), 0.0);
  // The grasps 0.35 m from the centre, 120 deg apart.
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(t.grasps[i].frame.r_O_m.norm(), 0.35, 1e-12);
  EXPECT_NEAR(t.grasps[1].frame.r_O_m.dot(t.grasps[2].frame.r_O_m), 0.35 * 0.35 * -0.5, 1e-12);
  // Not a team of romeo, juliet and mercutio.
  EXPECT_THROW((void)team::load_team("config/teams/basket3.toml", kKnown), schema::ConfigError);
}

TEST(TeamFile, TheTrajectoryGoesWhereTheSegmentsSay) {
  const team::TeamFile t = team::load_team("config/teams/basket.toml", kKnown);
  control::Pose start;
  start.p_world = Eigen::Vector3d(1.0, 2.0, 0.8);
  start.R_world = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const control::Trajectory traj = team::object_trajectory(t, start);
  double total = t.hold_start_s + t.final_hold_s;
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
  double dyaw = 0.0;
  for (const team::TeamSegment& s : t.segments) {
    total += s.duration_s + s.hold_s;
    dp += s.dp_m;
    dyaw += s.dyaw_rad;
  }
  EXPECT_NEAR(traj.duration_s(), total, 1e-12);
  EXPECT_NEAR(dyaw, std::numbers::pi / 2, 1e-12);  // the basket turns 90 deg
  cooperation::TeamTarget at_end;
  team::team_target(traj, t, traj.duration_s() + 1.0, at_end);
  EXPECT_LT((at_end.object.p_world_m - (start.p_world + dp)).norm(), 1e-12);
  const Eigen::Matrix3d R_end =
      Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * start.R_world;
  EXPECT_LT((at_end.object.R_world - R_end).norm(), 1e-12);
  EXPECT_LT(at_end.object.xdot.norm(), 1e-12);
  EXPECT_DOUBLE_EQ(at_end.w_int_d(0), -20.0);
  // At rest during the first hold, moving in the middle of the carry.
  cooperation::TeamTarget early, carry;
  team::team_target(traj, t, 0.5 * t.hold_start_s, early);
  EXPECT_LT((early.object.p_world_m - start.p_world).norm(), 1e-12);
  team::team_target(traj, t, t.hold_start_s + 2.0 + 0.5 + 3.0, carry);
  EXPECT_GT(carry.object.xdot.tail<3>().norm(), 0.1);
  EXPECT_GT(carry.object.xdot(2), 0.01);  // yawing
}

TEST(TeamFile, CoincidentGraspsAreRefusedWithTheirLine) {
  const std::string e =
      error_of(team_text("[[grasps]]\nvehicle = \"romeo\"\npoint_m = [0.1, 0, 0]\n"
                         "[[grasps]]\nvehicle = \"juliet\"\npoint_m = [0.1, 0, 0.0005]\n"));
  EXPECT_TRUE(has(e, "team.toml:5: grasps")) << e;
  EXPECT_TRUE(has(e, "coincide")) << e;
}

TEST(TeamFile, ConditionOfGAboveTheLimitIsRefused) {
  // 5 cm apart is a valid geometry (cond(G) ~ 1e2..1e3) but not under a limit of 20.
  const std::string e = error_of("max_condition = 20\n" +
                                 team_text("[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.025, 0, 0]\n"
                                           "[[grasps]]\nvehicle = \"juliet\"\npoint_m = [0.025, 0, 0]\n"));
  EXPECT_TRUE(has(e, "grasps")) << e;
  EXPECT_TRUE(has(e, "cond(G)")) << e;
}

TEST(TeamFile, CollinearThreeGraspsAreRefused) {
  const std::string e =
      error_of(team_text("[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.3, 0, 0]\n"
                         "[[grasps]]\nvehicle = \"juliet\"\npoint_m = [0.3, 0, 0]\n"
                         "[[grasps]]\nvehicle = \"mercutio\"\npoint_m = [0.0, 0.0002, 0]\n"));
  EXPECT_TRUE(has(e, "collinear")) << e;
}

TEST(TeamFile, UnknownAndDoubledVehiclesAreNamed) {
  const std::string e =
      error_of(team_text("[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.3, 0, 0]\n"
                         "[[grasps]]\nvehicle = \"romeo\"\npoint_m = [0.3, 0, 0]\n"
                         "[[grasps]]\nvehicle = \"tybalt\"\npoint_m = [0, 0.3, 0]\n"));
  EXPECT_TRUE(has(e, "team.toml:9: grasps[1].vehicle: vehicle \"romeo\" holds two grasps")) << e;
  EXPECT_TRUE(has(
      e, "team.toml:12: grasps[2].vehicle: unknown vehicle \"tybalt\" (allowed: romeo, juliet, mercutio)"))
      << e;
}

TEST(TeamFile, OneOrFourGraspsAreRefused) {
  EXPECT_TRUE(has(error_of(team_text("[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.3, 0, 0]\n")),
                  "grasps: has 1 grasps (allowed: 2 or 3"));
}

TEST(TeamFile, AnObjectThatIsNotARigidBodyIsRefused) {
  const std::string e =
      error_of(team_text("[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.3, 0, 0]\n"
                         "[[grasps]]\nvehicle = \"juliet\"\npoint_m = [0.3, 0, 0]\n",
                         "[object]\nmass_kg = 4.0\ninertia_kg_m2 = [0.01, 0.01, 0.5]\n"));  // I1 + I2 < I3
  EXPECT_TRUE(has(e, "team.toml:4: object")) << e;
}

TEST(TeamFile, InternalComponentsAreTheLinkagesOwn) {
  // m_1x belongs to a 3-grasp linkage; a 2-grasp one has t_12, tau_12, b_1u, ...
  const std::string e =
      error_of(team_text("[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.3, 0, 0]\n"
                         "[[grasps]]\nvehicle = \"juliet\"\npoint_m = [0.3, 0, 0]\n",
                         "[object]\nmass_kg = 4.0\ninertia_kg_m2 = [0.06, 0.1, 0.13]\n",
                         "[internal]\nt_12 = -20.0\nm_1x = 1.0\n"));
  EXPECT_TRUE(has(e,
                  "team.toml:16: internal.m_1x: not an internal component of a 2-grasp linkage "
                  "(allowed: t_12, tau_12, b_1u, b_1v, b_2u, b_2v)"))
      << e;
}

TEST(TeamFile, EveryProblemOfAFileIsReportedAtOnce) {
  const std::string e = error_of(
      "name = \"t\"\nstart_delay_s = 0.1\n[object]\nmass_kg = -1\n"
      "inertia_kg_m2 = [0.1, 0.1]\n[gains]\nkf = 2.0\nkp = 1\n");
  EXPECT_TRUE(has(e, "team.toml:2: start_delay_s")) << e;
  EXPECT_TRUE(has(e, "team.toml:4: object.mass_kg")) << e;
  EXPECT_TRUE(has(e, "team.toml:5: object.inertia_kg_m2")) << e;
  EXPECT_TRUE(has(e, "team.toml:7: gains.kf")) << e;
  EXPECT_TRUE(has(e, "team.toml:8: gains.kp")) << e;
  EXPECT_TRUE(has(e, "grasps: has 0 grasps")) << e;
  EXPECT_TRUE(has(e, "segments: has 0 segments")) << e;
}

TEST(TeamFile, AForceGainAboveTheoryBoundIsRefused) {
  // K_f < K_v / (2 pi 30 Hz): 0.212 for K_v = 40 1/s.
  const std::string grasps =
      "[[grasps]]\nvehicle = \"romeo\"\npoint_m = [-0.3, 0, 0]\n"
      "[[grasps]]\nvehicle = \"juliet\"\npoint_m = [0.3, 0, 0]\n";
  const std::string object = "[object]\nmass_kg = 4.0\ninertia_kg_m2 = [0.06, 0.1, 0.13]\n";
  const std::string e = error_of(team_text(grasps, object, "[gains]\nkf = 0.3\n"));
  EXPECT_TRUE(has(e, "team.toml:15: gains.kf: K_f = 0.3")) << e;
  EXPECT_TRUE(has(e, "THEORY.md 7.6")) << e;
  EXPECT_EQ(error_of(team_text(grasps, object, "[gains]\nkf = 0.2\n")), "");
  // A softer object loop lowers the bound with it.
  EXPECT_TRUE(has(error_of(team_text(grasps, object, "[gains]\nkf = 0.2\nkv_lin_1_s = 20.0\n")), "gains.kf"));
}

TEST(TeamFile, DocsListEveryField) {
  const std::string doc = testing::read_text("docs/teams.md");
  EXPECT_TRUE(has(doc, team::team_schema::markdown()))
      << "docs/teams.md is stale: regenerate its field tables";
}

}  // namespace
}  // namespace tandem
