// Two vehicles carry one object in one MuJoCo world (issue 15), in one
// process: each runs the whole-body controller (our dynamics) with the
// decentralized grasp law of THEORY.md 7.6 (cooperation::GraspLaw) from its
// own state and its own wrist F/T sensor only, or both run the centralized
// baseline of 7.5; the plant is MuJoCo's own import of the two URDFs and a
// free 4 kg object welded to both tools (sim::TeamPlant). Checked on
// MuJoCo's ground truth: the object's pose against the target, the
// internal force (the welds' wrenches decomposed by G) against the desired
// squeeze, and each base's travel. The measurement is one cycle old, as
// behind the CAN bus.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "control/orientation_error.hpp"
#include "control/task_plan.hpp"
#include "control/trajectory.hpp"
#include "control/whole_body_controller.hpp"
#include "cooperation/centralized_law.hpp"
#include "cooperation/grasp_law.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/urdf/urdf_model.hpp"
#include "sim/team_plant.hpp"
#include "team/team_file.hpp"
#include "team/team_trajectory.hpp"
#include "tests/sim/vehicle_fixture.hpp"

namespace tandem {
namespace {

using cooperation::Vec3;
using cooperation::Vec6;
using testing::kArmature;

constexpr double kDt = 1e-3;
constexpr double kSqueezeN = -20.0;  // t_12 < 0: the vehicles press the object between them
constexpr double kGraspSeparationM = 0.7;

dynamics::Model vehicle_model() {
  dynamics::ModelOptions opt;
  opt.armature = kArmature;
  return dynamics::load_urdf_model(testing::kVehicleUrdf, opt);
}

struct Team {
  dynamics::Model model = vehicle_model();
  std::array<dynamics::VecX, 2> q0;
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
  std::vector<Vec3> r_O;
  std::vector<cooperation::Mat3> R_O_G;
  cooperation::ObjectModel object{4.0, Vec3(0.0, 0.0, -0.05), Vec3(0.06, 0.10, 0.13).asDiagonal()};
  cooperation::TeamGains gains;  // K_p 400, K_v 40, K_f 0.1
  cooperation::VecInternal w_int_d = squeeze();

  static cooperation::VecInternal squeeze() {
    cooperation::VecInternal w = cooperation::VecInternal::Zero(6);
    w(0) = kSqueezeN;
    return w;
  }
};

// romeo at the origin at its nominal posture; juliet facing it (yaw π),
// placed so that the two tools are kGraspSeparationM apart along world x
// with the same height: the object's frame O at their midpoint, world-aligned.
Team make_team() {
  Team t;
  const control::ControllerConfig cfg = testing::vehicle_controller_config(t.model);
  dynamics::Workspace ws(t.model);
  EXPECT_EQ(dynamics::forward_kinematics(t.model, ws, cfg.q_nominal), dynamics::Status::kOk);
  const dynamics::Transform T1 = dynamics::frame_pose(ws, cfg.ee);
  t.q0[0] = cfg.q_nominal;
  t.q0[1] = cfg.q_nominal;
  t.q0[1](0) = 2.0 * T1.p.x() + kGraspSeparationM;
  t.q0[1](1) = 2.0 * T1.p.y();
  t.q0[1](2) = std::numbers::pi;
  t.T_world_object.translation() = T1.p + Vec3(kGraspSeparationM / 2, 0.0, 0.0);
  t.r_O = {Vec3(-kGraspSeparationM / 2, 0.0, 0.0), Vec3(kGraspSeparationM / 2, 0.0, 0.0)};
  const cooperation::Mat3 Rz = Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()).toRotationMatrix();
  t.R_O_G = {T1.R, Rz * T1.R};
  return t;
}

sim::TeamSceneSpec scene(const Team& t, double mass_scale = 1.0) {
  sim::TeamSceneSpec s;
  s.name = "carry";
  for (const char* name : {"romeo", "juliet"}) s.members.push_back({name, testing::kVehicleUrdf, kArmature});
  s.object.mass_kg = t.object.mass() * mass_scale;
  s.object.com_m = t.object.com();
  s.object.inertia_com_kg_m2 = t.object.inertia_com() * mass_scale;
  return s;
}

enum class Law { kDecentralized, kCentralized };

struct Result {
  double rms_pos_m = 0, max_pos_m = 0, rms_ang_rad = 0, max_ang_rad = 0;
  double rms_tension_err_N = 0, max_tension_err_N = 0;
  double rms_moment_err_Nm = 0;  ///< the other internal components (torsion, bending), norm
  std::array<double, 2> base_travel_m{};
  double sensed_vs_truth_N = 0;  ///< max |sensed − weld force| per axis at the end
  bool limit_fault = false, dynamics_ok = true;
  Eigen::Vector3d end_p = Eigen::Vector3d::Zero();
};

Result carry(const Team& team, const control::Trajectory& traj, double measure_from_s, Law law,
             double plant_mass_scale = 1.0) {
  sim::TeamPlant plant(scene(team, plant_mass_scale));
  for (int k = 0; k < 2; ++k)
    plant.set_state(k, Eigen::VectorXd(team.q0[static_cast<std::size_t>(k)]), Eigen::VectorXd::Zero(9));
  plant.set_object_pose(team.T_world_object);
  plant.grasp();

  const cooperation::VirtualLinkage linkage(team.r_O);
  const cooperation::TeamGains& gains = team.gains;
  std::vector<cooperation::GraspLaw> laws;
  for (int i = 0; i < 2; ++i)
    laws.emplace_back(linkage, team.object, i, team.R_O_G[static_cast<std::size_t>(i)], gains);
  const cooperation::CentralizedLaw central(linkage, team.object, team.R_O_G, gains);

  std::vector<std::unique_ptr<control::WholeBodyController>> ctl;
  for (int k = 0; k < 2; ++k) {
    control::ControllerConfig c = testing::vehicle_controller_config(team.model);
    c.q_nominal(2) = team.q0[static_cast<std::size_t>(k)](2);
    ctl.push_back(std::make_unique<control::WholeBodyController>(team.model, c));
  }
  cooperation::TeamTarget target;
  target.w_int_d = team.w_int_d;

  Result r;
  std::array<Eigen::VectorXd, 2> tau{Eigen::VectorXd::Zero(9), Eigen::VectorXd::Zero(9)};
  std::array<Eigen::VectorXd, 2> q, qd;
  std::array<Vec6, 2> wrench_sensor{};
  std::array<Eigen::Vector2d, 2> base_last;
  for (int k = 0; k < 2; ++k)
    base_last[static_cast<std::size_t>(k)] = team.q0[static_cast<std::size_t>(k)].head<2>();
  std::array<cooperation::GraspInput, 2> in;
  std::array<cooperation::GraspCommand, 2> cmd;
  cooperation::CentralizedOutput cout_;
  int samples = 0;
  const int steps = static_cast<int>(traj.duration_s() / kDt);
  for (int step = 0; step < steps; ++step) {
    const double t = step * kDt;
    for (std::size_t k = 0; k < 2; ++k) {
      q[k] = plant.q(static_cast<int>(k));  // measured at the start of the cycle ...
      qd[k] = plant.qd(static_cast<int>(k));
      wrench_sensor[k] = plant.sensor_wrench(static_cast<int>(k));
    }
    // Ground truth of this instant: object pose against the target, internal force.
    const control::TaskReference ref = traj.evaluate(t);
    const Eigen::Isometry3d T_o = plant.T_world_object();
    if (t >= measure_from_s) {
      const double e_p = (T_o.translation() - ref.pose.p_world).norm();
      const double e_a = control::orientation_error(ref.pose.R_world, T_o.linear()).norm();
      cooperation::VecStack w(12);
      for (int k = 0; k < 2; ++k) w.segment<6>(6 * k) = plant.grasp_wrench_world(k);
      Vec6 w_res;
      cooperation::VecInternal w_int;
      linkage.decompose(T_o.linear(), w, w_res, w_int);
      const double e_t = w_int(0) - team.w_int_d(0);
      const double e_m = (w_int.tail(5) - team.w_int_d.tail(5)).norm();  // torsion, bending
      r.rms_moment_err_Nm += e_m * e_m;
      r.rms_pos_m += e_p * e_p;
      r.rms_ang_rad += e_a * e_a;
      r.rms_tension_err_N += e_t * e_t;
      r.max_pos_m = std::max(r.max_pos_m, e_p);
      r.max_ang_rad = std::max(r.max_ang_rad, e_a);
      r.max_tension_err_N = std::max(r.max_tension_err_N, std::abs(e_t));
      ++samples;
    }
    for (int k = 0; k < 2; ++k) plant.set_torque(k, tau[static_cast<std::size_t>(k)]);
    plant.step(kDt);  // ... while the previous command acts for this cycle
    target.object = control::to_target(ref);
    for (std::size_t k = 0; k < 2; ++k) {
      const control::RobotState s{t, q[k], qd[k], wrench_sensor[k], true};
      r.dynamics_ok = r.dynamics_ok && ctl[k]->compute_dynamics(s) == dynamics::Status::kOk &&
                      ctl[k]->sense(s) == dynamics::Status::kOk;
      const control::ControllerOutput& o = ctl[k]->output();
      const dynamics::TaskSpace& ts = ctl[k]->workspace().task;
      in[k].robot = {ts.Lambda, ts.mu, ts.p};
      in[k].R_W_G = o.R_world;
      in[k].p_W_G_m = o.p_world_m;
      in[k].twist_G = o.xdot;
      in[k].f_sensed = o.wrench_at_P;
      if (law == Law::kDecentralized) laws[k].update(target, in[k], cmd[k]);  // own state only
    }
    if (law == Law::kCentralized) central.update(target, in, cout_);
    for (std::size_t k = 0; k < 2; ++k) {
      const Vec6 F = law == Law::kDecentralized ? cmd[k].f : cout_.F[k];
      laws[k].update(target, in[k], cmd[k]);  // the grasp's desired motion, for the base feed-forward
      const control::RobotState s{t, q[k], qd[k], wrench_sensor[k], true};
      r.dynamics_ok = r.dynamics_ok &&
                      ctl[k]->apply_task_wrench(s, F, cmd[k].xdot_G_d.tail<3>(), cmd[k].xddot_G_d.tail<3>(),
                                                tau[k]) == dynamics::Status::kOk;
      r.limit_fault = r.limit_fault || ctl[k]->output().limits.fault();
      const Eigen::Vector2d b = q[k].head<2>();
      r.base_travel_m[k] += (b - base_last[k]).norm();
      base_last[k] = b;
    }
  }
  // What each controller sensed (filtered, tool weight removed) against the
  // weld's wrench on the object, at the end (at rest).
  for (int k = 0; k < 2; ++k) {
    const Vec6 truth = plant.grasp_wrench_world(k);
    r.sensed_vs_truth_N =
        std::max(r.sensed_vs_truth_N,
                 (ctl[static_cast<std::size_t>(k)]->output().wrench_at_P.tail<3>() - truth.tail<3>())
                     .cwiseAbs()
                     .maxCoeff());
  }
  r.rms_pos_m = std::sqrt(r.rms_pos_m / samples);
  r.rms_ang_rad = std::sqrt(r.rms_ang_rad / samples);
  r.rms_tension_err_N = std::sqrt(r.rms_tension_err_N / samples);
  r.rms_moment_err_Nm = std::sqrt(r.rms_moment_err_Nm / samples);
  r.end_p = plant.T_world_object().translation();
  return r;
}

void print(const char* what, const Result& r) {
  std::printf(
      "%s: object RMS %.2f mm (max %.2f), %.3f deg (max %.3f); squeeze error RMS %.2f N (max %.2f), "
      "internal moments %.2f N m; base travel %.3f / %.3f m\n",
      what, r.rms_pos_m * 1e3, r.max_pos_m * 1e3, r.rms_ang_rad * 180 / std::numbers::pi,
      r.max_ang_rad * 180 / std::numbers::pi, r.rms_tension_err_N, r.max_tension_err_N, r.rms_moment_err_Nm,
      r.base_travel_m[0], r.base_travel_m[1]);
}

control::Pose start_pose(const Team& t) {
  return control::Pose{t.T_world_object.linear(), t.T_world_object.translation()};
}

TEST(TeamCarry, HoldsTheObjectAndTheSqueeze) {
  const Team team = make_team();
  control::Trajectory traj(start_pose(team));
  traj.hold(3.0);
  const Result r = carry(team, traj, 1.0, Law::kDecentralized);
  print("hold (decentralized)", r);
  EXPECT_TRUE(r.dynamics_ok);
  EXPECT_FALSE(r.limit_fault);
  EXPECT_LT(r.rms_pos_m, 5e-3);
  EXPECT_LT(r.rms_ang_rad, 1.0 * std::numbers::pi / 180);
  EXPECT_LT(r.rms_tension_err_N, 2.0);
  EXPECT_LE(r.sensed_vs_truth_N, 0.1);  // the wrist sensors read what the welds carry
}

// The basket of issue 15 in short: lift 0.1 m, carry 1.2 m along x and
// 0.4 m along y while turning 30 deg, set down, with the 20 N squeeze.
control::Trajectory carry_path(const Team& team) {
  const control::Pose start = start_pose(team);
  control::Trajectory traj(start);
  traj.hold(0.5);
  control::Pose p = start;
  p.p_world.z() += 0.10;
  traj.move_to(p, 1.5);
  p.p_world += Vec3(1.2, 0.4, 0.0);
  p.R_world = Eigen::AngleAxisd(std::numbers::pi / 6, Vec3::UnitZ()).toRotationMatrix() * p.R_world;
  traj.move_to(p, 5.0);
  p.p_world.z() -= 0.10;
  traj.move_to(p, 1.5);
  traj.hold(1.0);
  return traj;
}

TEST(TeamCarry, DecentralizedCarriesLikeTheCentralizedBaseline) {
  const Team team = make_team();
  const control::Trajectory traj = carry_path(team);
  const Result d = carry(team, traj, 0.5, Law::kDecentralized);
  const Result c = carry(team, traj, 0.5, Law::kCentralized);
  print("carry (decentralized)", d);
  print("carry (centralized)", c);
  for (const Result* r : {&d, &c}) {
    EXPECT_TRUE(r->dynamics_ok);
    EXPECT_FALSE(r->limit_fault);
    EXPECT_LE(r->rms_pos_m, 5e-3);                            // issue 15: object RMS <= 5 mm
    EXPECT_LE(r->rms_ang_rad, 1.0 * std::numbers::pi / 180);  // and <= 1 deg during the carry
    EXPECT_LE(r->rms_tension_err_N, 2.0);                     // internal force RMS <= 2 N
    // Both bases carried the object (the arms alone reach ~0.5 m).
    EXPECT_GE(r->base_travel_m[0], 1.0);
    EXPECT_GE(r->base_travel_m[1], 1.0);
    EXPECT_LE(r->sensed_vs_truth_N, 0.5);
  }
  // Decentralized within 2x the centralized errors (issue 15); a floor of
  // 0.5 mm / 0.5 N where the centralized figure is tiny.
  EXPECT_LE(d.rms_pos_m, std::max(2.0 * c.rms_pos_m, 0.5e-3));
  EXPECT_LE(d.rms_tension_err_N, std::max(2.0 * c.rms_tension_err_N, 0.5));
  // It ended where the trajectory ends.
  EXPECT_LT((d.end_p - traj.end_pose().p_world).norm(), 5e-3);
}

TEST(TeamCarry, AnObjectHeavierThanItsModelIsStillCarried) {
  // +20 % mass and inertia in the plant; the laws keep the 4 kg model.
  const Team team = make_team();
  const control::Trajectory traj = carry_path(team);
  const Result d = carry(team, traj, 0.5, Law::kDecentralized, 1.2);
  print("carry, object 20 % heavier (decentralized)", d);
  EXPECT_TRUE(d.dynamics_ok);
  EXPECT_FALSE(d.limit_fault);
  EXPECT_LE(d.rms_pos_m, 5e-3);
  EXPECT_LE(d.rms_ang_rad, 1.0 * std::numbers::pi / 180);
  // The 0.8 kg the model does not have (7.8 N) is shared by the motion
  // loops, not by the load shares, and the proportional force loop (K_f =
  // 0.1) rejects only a part of what that puts into the squeeze: measured
  // 2.3 N RMS, against 0.2 N with the right mass. Bound: 3 N.
  EXPECT_LE(d.rms_tension_err_N, 3.0);
}

// The shipped team file config/teams/basket.toml, in this plant: its
// grasp geometry is the start of make_team() (checked), and its object,
// gains, squeeze and 3 m / 90 deg path are what both laws run.
TEST(TeamCarry, TheBasketTeamFile) {
  Team team = make_team();
  const std::vector<std::string> vehicles{"romeo", "juliet"};
  const team::TeamFile file = team::load_team("config/teams/basket.toml", vehicles);
  ASSERT_EQ(file.grasps.size(), 2U);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(file.grasps[i].vehicle, vehicles[i]);
    EXPECT_LT((file.grasps[i].frame.r_O_m - team.r_O[i]).norm(), 1e-12) << "grasp " << i;
    EXPECT_LT((file.grasps[i].frame.R_O_G - team.R_O_G[i]).norm(), 1e-9) << "grasp " << i;
  }
  team.object = *file.object;
  team.gains = file.gains;
  team.w_int_d = file.w_int_d;
  const control::Trajectory traj = team::object_trajectory(file, start_pose(team));
  const Result d = carry(team, traj, file.hold_start_s, Law::kDecentralized);
  const Result c = carry(team, traj, file.hold_start_s, Law::kCentralized);
  print("basket (decentralized)", d);
  print("basket (centralized)", c);
  for (const Result* r : {&d, &c}) {
    EXPECT_TRUE(r->dynamics_ok);
    EXPECT_FALSE(r->limit_fault);
    EXPECT_LE(r->rms_pos_m, 5e-3);
    EXPECT_LE(r->rms_ang_rad, 1.0 * std::numbers::pi / 180);
    EXPECT_LE(r->rms_tension_err_N, 2.0);
    EXPECT_LE(r->rms_moment_err_Nm, 2.0);
    EXPECT_GE(r->base_travel_m[0], 2.5);  // the carry is 3 m
    EXPECT_GE(r->base_travel_m[1], 2.5);
  }
  EXPECT_LE(d.rms_pos_m, std::max(2.0 * c.rms_pos_m, 0.5e-3));
  EXPECT_LE(d.rms_tension_err_N, std::max(2.0 * c.rms_tension_err_N, 0.5));
  EXPECT_LT((d.end_p - traj.end_pose().p_world).norm(), 5e-3);
}

}  // namespace
}  // namespace tandem
