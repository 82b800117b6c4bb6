// A team's world and the team in one process (sim/team): every vehicle is
// placed from the team file with its tool at its grasp (MuJoCo's own
// kinematics, against the team file's frames), a grasp no vehicle can reach
// at its nominal posture is refused with the field named, and the vehicles'
// own controllers (robot::WbcController, the one tandem-rt runs) carry the
// basket without buses, decentralized and centralized, within issue 15's
// bounds on MuJoCo's ground truth.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "robot/wbc_controller.hpp"
#include "schema/config_error.hpp"
#include "sim/team/in_process.hpp"
#include "sim/team/team_world.hpp"
#include "team/team_file.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem {
namespace {

struct Vehicles {
  std::vector<vehicle::VehicleConfig> files;
  std::vector<const vehicle::VehicleConfig*> ptrs;
  explicit Vehicles(const team::TeamFile& t) {
    for (const team::TeamGrasp& g : t.grasps)
      files.push_back(vehicle::load_vehicle("config/vehicles/" + g.vehicle + ".toml"));
    for (const auto& f : files) ptrs.push_back(&f);
  }
};

TEST(TeamWorld, EveryToolStartsAtItsGrasp) {
  for (const char* path : {"config/teams/basket.toml", "config/teams/basket3.toml"}) {
    SCOPED_TRACE(path);
    const team::TeamFile t = team::load_team(path);
    const Vehicles v(t);
    Eigen::Isometry3d T_W_O;
    const auto plant = sim::make_team_world(t, v.ptrs, T_W_O);
    ASSERT_TRUE(plant->grasped());
    EXPECT_LT((T_W_O.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12) << "level, at yaw 0";
    for (std::size_t k = 0; k < t.grasps.size(); ++k) {
      const Eigen::Isometry3d T = plant->T_world_tool(static_cast<int>(k));
      const cooperation::GraspFrame& g = t.grasps[k].frame;
      EXPECT_LT((T.translation() - T_W_O * g.r_O_m).norm(), 1e-6) << "grasp " << k;
      EXPECT_LT((T.linear() - T_W_O.linear() * g.R_O_G).norm(), 1e-6) << "grasp " << k;
      // At the vehicle's nominal arm posture.
      const Eigen::VectorXd q = plant->q(static_cast<int>(k));
      for (Eigen::Index i = 3; i < q.size(); ++i)
        EXPECT_DOUBLE_EQ(q(i), v.files[k].robot.q_nominal[static_cast<std::size_t>(i)]);
    }
  }
}

TEST(TeamWorld, AGraspTheVehicleCannotReachIsRefused) {
  // juliet's grasp pitched 30 deg down: no turn of the vehicle puts its tool there (a roll
  // at this 90 deg pitch would be one: it is a turn about the vertical).
  std::string text;
  {
    std::ifstream in("config/teams/basket.toml");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::string from = "rpy_deg = [0.0, 90.0, 180.0]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "rpy_deg = [0.0, 60.0, 180.0]");
  const std::string path = ::testing::TempDir() + "tilted_basket.toml";
  std::ofstream(path) << text;
  const team::TeamFile t = team::load_team(path);
  const Vehicles v(t);
  Eigen::Isometry3d T_W_O;
  try {
    (void)sim::make_team_world(t, v.ptrs, T_W_O);
    FAIL() << "a tilted grasp was accepted";
  } catch (const schema::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("grasps[1] (juliet): rpy_deg"), std::string::npos) << what;
    EXPECT_NE(what.find("tilted"), std::string::npos) << what;
  }
}

TEST(TeamController, AVehicleOutsideTheTeamIsRefused) {
  const team::TeamFile t = team::load_team("config/teams/basket.toml");
  const vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/benvolio.toml");
  try {
    robot::WbcController c(v, t, v.name);
    FAIL() << "benvolio holds no grasp of the basket";
  } catch (const schema::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no grasp is held by vehicle \"benvolio\""), std::string::npos) << what;
    EXPECT_NE(what.find("romeo, juliet"), std::string::npos) << what;
  }
}

TEST(TeamInProcess, TheVehiclesOwnControllersCarryTheBasket) {
  const team::TeamFile t = team::load_team("config/teams/basket.toml");
  const Vehicles v(t);
  const sim::InProcessReport d = sim::run_in_process(t, v.ptrs, sim::TeamLaw::kDecentralized);
  const sim::InProcessReport c = sim::run_in_process(t, v.ptrs, sim::TeamLaw::kCentralized);
  for (const sim::InProcessReport* r : {&d, &c}) {
    const sim::TeamReport& x = r->truth;
    std::printf("%s: object RMS %.3f mm, %.4f deg; worst tension RMS %.3f N; %.2f s wall\n",
                r == &d ? "decentralized" : "centralized", x.rms_pos_m() * 1e3,
                x.rms_ang_rad() * 180 / std::numbers::pi, x.rms_tension_err_N(), r->wall_s);
    EXPECT_FALSE(r->faulted) << "fault bits 0x" << std::hex << r->fault_bits;
    EXPECT_GT(x.samples, 10000u);
    EXPECT_LE(x.rms_pos_m(), 5e-3);
    EXPECT_LE(x.rms_ang_rad(), 1.0 * std::numbers::pi / 180);
    EXPECT_LE(x.rms_tension_err_N(), 2.0);
    EXPECT_LE(x.end_pos_err_m, 5e-3);
    EXPECT_GE(x.bases.size(), 2u);
  }
  EXPECT_LE(d.truth.rms_pos_m(), std::max(2.0 * c.truth.rms_pos_m(), 0.5e-3));
  EXPECT_LE(d.truth.rms_tension_err_N(), std::max(2.0 * c.truth.rms_tension_err_N(), 0.5));
}

}  // namespace
}  // namespace tandem
