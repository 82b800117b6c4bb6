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
#include "cooperation/augmented_object.hpp"
#include "cooperation/centralized_law.hpp"
#include "cooperation/grasp_law.hpp"
#include "cooperation/grasp_transfer.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/op_space.hpp"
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
  std::vector<std::string> names;
  std::vector<dynamics::VecX> q0;
  Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
  std::vector<Vec3> r_O;
  std::vector<cooperation::Mat3> R_O_G;
  cooperation::ObjectModel object{4.0, Vec3(0.0, 0.0, -0.05), Vec3(0.06, 0.10, 0.13).asDiagonal()};
  cooperation::TeamGains gains;  // K_p 400, K_v 40, K_f 0.1
  cooperation::VecInternal w_int_d;
  [[nodiscard]] int size() const { return static_cast<int>(names.size()); }
  [[nodiscard]] int tensions() const { return size() == 2 ? 1 : 3; }
};

// The vehicles at their nominal postures around the object, each facing
// its centre: grasp k at radius `radius_m` and angle phi_k in the object's
// frame O (world-aligned, at the tools' height), vehicle k turned to
// phi_k + π so that its tool's z axis points into the object. Vehicle 0
// stands at the origin. The tools are then exactly at the grasp points with
// the grasp frames R_O_Gk = Rz(phi_k + π) R_tool(q_n).
Team make_team(const std::vector<std::string>& names, const std::vector<double>& phi, double radius_m) {
  Team t;
  t.names = names;
  const control::ControllerConfig cfg = testing::vehicle_controller_config(t.model);
  dynamics::Workspace ws(t.model);
  EXPECT_EQ(dynamics::forward_kinematics(t.model, ws, cfg.q_nominal), dynamics::Status::kOk);
  const dynamics::Transform T1 = dynamics::frame_pose(ws, cfg.ee);  // the tool of a vehicle at the origin
  const auto yaw = [](double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); };
  const auto grasp_point = [&](std::size_t k) {
    return Vec3(radius_m * std::cos(phi[k]), radius_m * std::sin(phi[k]), 0.0);
  };
  // O such that vehicle 0's base is at the origin.
  const double psi0 = phi[0] + std::numbers::pi;
  t.T_world_object.translation() = yaw(psi0) * T1.p - grasp_point(0);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double psi = std::remainder(phi[k] + std::numbers::pi, 2.0 * std::numbers::pi);
    const Vec3 tool = t.T_world_object.translation() + grasp_point(k);
    const Vec3 base = tool - yaw(psi) * T1.p;
    dynamics::VecX q = cfg.q_nominal;
    q(0) = base.x();
    q(1) = base.y();
    q(2) = psi;
    t.q0.push_back(q);
    t.r_O.push_back(grasp_point(k));
    t.R_O_G.push_back(yaw(psi) * T1.R);
  }
  t.w_int_d = cooperation::VecInternal::Zero(6 * t.size() - 6);
  return t;
}

// romeo and juliet 0.7 m apart along x, a 20 N squeeze.
Team make_team() {
  Team t = make_team({"romeo", "juliet"}, {std::numbers::pi, 0.0}, kGraspSeparationM / 2);
  t.w_int_d(0) = kSqueezeN;
  return t;
}

sim::TeamSceneSpec scene(const Team& t, double mass_scale = 1.0) {
  sim::TeamSceneSpec s;
  s.name = "carry";
  for (const std::string& name : t.names) s.members.push_back({name, testing::kVehicleUrdf, kArmature});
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
  std::vector<double> base_travel_m;
  double sensed_vs_truth_N = 0;   ///< max |sensed − weld force| per axis at the end
  double sensed_vs_truth_Nm = 0;  ///< the same for the moment about the tool point
  bool limit_fault = false, dynamics_ok = true;
  Eigen::Vector3d end_p = Eigen::Vector3d::Zero();
};

Result carry(const Team& team, const control::Trajectory& traj, double measure_from_s, Law law,
             double plant_mass_scale = 1.0) {
  const auto n = static_cast<std::size_t>(team.size());
  sim::TeamPlant plant(scene(team, plant_mass_scale));
  for (std::size_t k = 0; k < n; ++k)
    plant.set_state(static_cast<int>(k), Eigen::VectorXd(team.q0[k]), Eigen::VectorXd::Zero(9));
  plant.set_object_pose(team.T_world_object);
  plant.grasp();

  const cooperation::VirtualLinkage linkage(team.r_O);
  std::vector<cooperation::GraspLaw> laws;
  for (std::size_t k = 0; k < n; ++k)
    laws.emplace_back(linkage, team.object, static_cast<int>(k), team.R_O_G[k], team.gains);
  const cooperation::CentralizedLaw central(linkage, team.object, team.R_O_G, team.gains);

  std::vector<std::unique_ptr<control::WholeBodyController>> ctl;
  for (std::size_t k = 0; k < n; ++k) {
    control::ControllerConfig c = testing::vehicle_controller_config(team.model);
    c.q_nominal(2) = team.q0[k](2);
    ctl.push_back(std::make_unique<control::WholeBodyController>(team.model, c));
  }
  cooperation::TeamTarget target;
  target.w_int_d = team.w_int_d;

  Result r;
  r.base_travel_m.assign(n, 0.0);
  std::vector<Eigen::VectorXd> tau(n, Eigen::VectorXd::Zero(9)), q(n), qd(n);
  std::vector<Vec6> wrench_sensor(n);
  std::vector<Eigen::Vector2d> base_last;
  for (std::size_t k = 0; k < n; ++k) base_last.push_back(team.q0[k].head<2>());
  std::vector<cooperation::GraspInput> in(n);
  std::vector<cooperation::GraspCommand> cmd(n);
  cooperation::CentralizedOutput central_out;
  const int nt = team.tensions();
  const auto ni = static_cast<Eigen::Index>(team.w_int_d.size());
  int samples = 0;
  const int steps = static_cast<int>(traj.duration_s() / kDt);
  for (int step = 0; step < steps; ++step) {
    const double t = step * kDt;
    for (std::size_t k = 0; k < n; ++k) {
      q[k] = plant.q(static_cast<int>(k));  // measured at the start of the cycle ...
      qd[k] = plant.qd(static_cast<int>(k));
      wrench_sensor[k] = plant.sensor_wrench(static_cast<int>(k));
    }
    // Ground truth of this instant: object pose against the target, internal forces.
    const control::TaskReference ref = traj.evaluate(t);
    const Eigen::Isometry3d T_o = plant.T_world_object();
    if (t >= measure_from_s) {
      const double e_p = (T_o.translation() - ref.pose.p_world).norm();
      const double e_a = control::orientation_error(ref.pose.R_world, T_o.linear()).norm();
      cooperation::VecStack w(static_cast<Eigen::Index>(6 * n));
      for (std::size_t k = 0; k < n; ++k)
        w.segment<6>(static_cast<Eigen::Index>(6 * k)) = plant.grasp_wrench_world(static_cast<int>(k));
      Vec6 w_res;
      cooperation::VecInternal w_int;
      linkage.decompose(T_o.linear(), w, w_res, w_int);
      // The worst linkage member's tension error, and the internal moments.
      const double e_t = (w_int.head(nt) - team.w_int_d.head(nt)).cwiseAbs().maxCoeff();
      const double e_m = (w_int.tail(ni - nt) - team.w_int_d.tail(ni - nt)).norm();
      r.rms_moment_err_Nm += e_m * e_m;
      r.rms_pos_m += e_p * e_p;
      r.rms_ang_rad += e_a * e_a;
      r.rms_tension_err_N += e_t * e_t;
      r.max_pos_m = std::max(r.max_pos_m, e_p);
      r.max_ang_rad = std::max(r.max_ang_rad, e_a);
      r.max_tension_err_N = std::max(r.max_tension_err_N, e_t);
      ++samples;
    }
    for (std::size_t k = 0; k < n; ++k) plant.set_torque(static_cast<int>(k), tau[k]);
    plant.step(kDt);  // ... while the previous command acts for this cycle
    target.object = control::to_target(ref);
    for (std::size_t k = 0; k < n; ++k) {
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
      // Vehicle k's own law, from its own inputs only (the centralized run
      // uses it for the grasp's desired motion, the base feed-forward).
      laws[k].update(target, in[k], cmd[k]);
    }
    if (law == Law::kCentralized) central.update(target, in, central_out);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec6 F = law == Law::kDecentralized ? cmd[k].f : central_out.F[k];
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
  for (std::size_t k = 0; k < n; ++k) {
    const Vec6 diff = ctl[k]->output().wrench_at_P - plant.grasp_wrench_world(static_cast<int>(k));
    r.sensed_vs_truth_N = std::max(r.sensed_vs_truth_N, diff.tail<3>().cwiseAbs().maxCoeff());
    r.sensed_vs_truth_Nm = std::max(r.sensed_vs_truth_Nm, diff.head<3>().cwiseAbs().maxCoeff());
  }
  r.rms_pos_m = std::sqrt(r.rms_pos_m / samples);
  r.rms_ang_rad = std::sqrt(r.rms_ang_rad / samples);
  r.rms_tension_err_N = std::sqrt(r.rms_tension_err_N / samples);
  r.rms_moment_err_Nm = std::sqrt(r.rms_moment_err_Nm / samples);
  r.end_p = plant.T_world_object().translation();
  return r;
}

void print(const char* what, const Result& r) {
  std::string bases;
  for (const double b : r.base_travel_m)
    bases += (bases.empty() ? "" : " / ") + std::to_string(b).substr(0, 5);
  std::printf(
      "%s: object RMS %.2f mm (max %.2f), %.3f deg (max %.3f); tension error RMS %.2f N (max %.2f), "
      "internal moments %.2f N m; base travel %s m; sensed vs weld at the end %.3f N, %.3f N m\n",
      what, r.rms_pos_m * 1e3, r.max_pos_m * 1e3, r.rms_ang_rad * 180 / std::numbers::pi,
      r.max_ang_rad * 180 / std::numbers::pi, r.rms_tension_err_N, r.max_tension_err_N, r.rms_moment_err_Nm,
      bases.c_str(), r.sensed_vs_truth_N, r.sensed_vs_truth_Nm);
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
  EXPECT_LE(r.sensed_vs_truth_Nm, 0.05);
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

// A shipped team file in this plant: its grasp geometry is the start of
// `team` (checked), and its object, gains, internal forces and path are
// what both laws run; the bounds on MuJoCo's ground truth.
void run_team_file(Team team, const char* path, const char* label, double min_base_travel_m) {
  const team::TeamFile file = team::load_team(path, team.names);
  ASSERT_EQ(file.grasps.size(), team.names.size());
  for (std::size_t i = 0; i < file.grasps.size(); ++i) {
    EXPECT_EQ(file.grasps[i].vehicle, team.names[i]);
    EXPECT_LT((file.grasps[i].frame.r_O_m - team.r_O[i]).norm(), 1e-12) << "grasp " << i;
    EXPECT_LT((file.grasps[i].frame.R_O_G - team.R_O_G[i]).norm(), 1e-9) << "grasp " << i;
  }
  team.object = *file.object;
  team.gains = file.gains;
  team.w_int_d = file.w_int_d;
  const control::Trajectory traj = team::object_trajectory(file, start_pose(team));
  const Result d = carry(team, traj, file.hold_start_s, Law::kDecentralized);
  const Result c = carry(team, traj, file.hold_start_s, Law::kCentralized);
  print((std::string(label) + " (decentralized)").c_str(), d);
  print((std::string(label) + " (centralized)").c_str(), c);
  for (const Result* r : {&d, &c}) {
    EXPECT_TRUE(r->dynamics_ok);
    EXPECT_FALSE(r->limit_fault);
    EXPECT_LE(r->rms_pos_m, 5e-3);
    EXPECT_LE(r->rms_ang_rad, 1.0 * std::numbers::pi / 180);
    EXPECT_LE(r->rms_tension_err_N, 2.0);  // the worst linkage member
    EXPECT_LE(r->rms_moment_err_Nm, 2.0);
    for (const double b : r->base_travel_m) EXPECT_GE(b, min_base_travel_m);
    // At rest at the end, each wrist sensor reads its weld's wrench, the
    // moments included (the three-grasp tray loads every grasp moment).
    EXPECT_LE(r->sensed_vs_truth_N, 0.1);
    EXPECT_LE(r->sensed_vs_truth_Nm, 0.05);
  }
  EXPECT_LE(d.rms_pos_m, std::max(2.0 * c.rms_pos_m, 0.5e-3));
  EXPECT_LE(d.rms_tension_err_N, std::max(2.0 * c.rms_tension_err_N, 0.5));
  EXPECT_LT((d.end_p - traj.end_pose().p_world).norm(), 5e-3);
}

// config/teams/basket.toml: romeo and juliet, 4 kg basket, 3 m turning 90 deg.
TEST(TeamCarry, TheBasketTeamFile) {
  run_team_file(make_team(), "config/teams/basket.toml", "basket", 2.5);
}

// config/teams/basket3.toml: the 3-grasp linkage (three tensions and three
// grasp moments), a 6 kg tray carried 1.6 m.
TEST(TeamCarry, TheThreeVehicleTrayTeamFile) {
  run_team_file(make_team({"romeo", "juliet", "benvolio"},
                          {std::numbers::pi, -std::numbers::pi / 3, std::numbers::pi / 3}, 0.35),
                "config/teams/basket3.toml", "basket3", 1.2);
}

// THEORY.md 10, oracle test 22: Λ_⊕ is the inertia of robots + rigid object
// as one closed-chain system. With Γ_i = J_iᵀ G_res,i F_O (no null-space
// torque), the object accelerates by ẍ_O = Λ_⊕⁻¹(F_O − μ_⊕ − p_⊕) (our
// dynamics and cooperation/), against MuJoCo's constrained forward dynamics
// of the welded team at rest. Two properties of MuJoCo's constraints bound
// what such a comparison can show. Its welds are soft, regularised by
// (1 − d)/d with the impedance d ≤ 0.9999, so its acceleration differs from
// the rigid one by O((1 − d)/d): the test shows the difference shrinking
// tenfold per decade of (1 − d) and bounds it at the stiffest weld MuJoCo
// allows (THEORY.md's 1e-6 is out of a soft-constraint simulator's reach).
// And MuJoCo imposes a constraint on J q̈ alone, leaving out the J̇ q̇ of
// the constraint (the drift it leaves is corrected by its reference
// acceleration), so a moving team differs at second order in the velocity:
// measured 3.5 % of ẍ_O at ω = 0.37 rad/s, v = 0.19 m/s whatever d, while
// the weld's constraint velocity was 1e-16. Hence at rest; μ_⊕ is checked
// by the DecentralizedShare/AugmentedObject tests instead.
Vec6 oracle22_error(const Team& team, double impedance, const Vec6& twist_O, const Vec6& F_O, Vec6* predicted,
                    Vec6* simulated) {
  const auto n = static_cast<std::size_t>(team.size());
  sim::TeamSceneSpec spec = scene(team);
  spec.weld_impedance = impedance;
  spec.solver_tolerance = 1e-15;
  spec.solver_iterations = 1000;
  sim::TeamPlant plant(spec);
  const cooperation::VirtualLinkage linkage(team.r_O);
  const Eigen::Isometry3d T_o = team.T_world_object;
  const cooperation::Mat3& R = T_o.linear();
  const Vec3 omega = twist_O.head<3>();
  std::vector<cooperation::OperationalTerms> robots;
  std::vector<Vec3> r_W;
  const control::ControllerConfig cfg = testing::vehicle_controller_config(team.model);
  for (std::size_t k = 0; k < n; ++k) {
    dynamics::Workspace ws(team.model);
    const Vec3 r = R * team.r_O[k];
    const dynamics::VecX zero = dynamics::VecX::Zero(9);
    EXPECT_EQ(dynamics::operational_space(team.model, ws, cfg.ee, team.q0[k], zero, dynamics::Task::kPose),
              dynamics::Status::kOk);
    const dynamics::VecX qd = ws.task.Jbar * cooperation::twist_to_grasp(r, twist_O);  // J J̄ = I
    EXPECT_EQ(dynamics::operational_space(team.model, ws, cfg.ee, team.q0[k], qd, dynamics::Task::kPose),
              dynamics::Status::kOk);
    EXPECT_FALSE(ws.task.damped);
    robots.push_back({ws.task.Lambda, ws.task.mu, ws.task.p});
    r_W.push_back(r);
    plant.set_state(static_cast<int>(k), Eigen::VectorXd(team.q0[k]), Eigen::VectorXd(qd));
    const Vec6 F_i = linkage.resultant_block(static_cast<int>(k), R) * F_O;
    plant.set_torque(static_cast<int>(k), Eigen::VectorXd(ws.task.J.transpose() * F_i));
  }
  plant.set_object_pose(T_o);
  plant.set_object_twist(twist_O);
  plant.grasp();
  const cooperation::OperationalTerms aug =
      cooperation::augmented_object(team.object.terms(R, omega), robots, r_W, omega);
  *predicted = aug.Lambda.ldlt().solve(F_O - aug.mu - aug.p);
  *simulated = plant.object_acceleration();
  return *simulated - *predicted;
}

TEST(TeamCarry, Oracle22AugmentedObjectAgainstMuJoCosConstrainedDynamics) {
  for (const int n : {2, 3}) {
    const Team team = n == 2
                          ? make_team()
                          : make_team({"romeo", "juliet", "benvolio"},
                                      {std::numbers::pi, -std::numbers::pi / 3, std::numbers::pi / 3}, 0.35);
    const Vec6 twist_O = Vec6::Zero();
    Vec6 F_O;
    F_O << 3.0, -2.0, 1.5, 20.0, -10.0, 60.0;  // N m, N: lifts and turns it
    std::vector<double> rel_err;
    for (const double d : {0.99, 0.999, 0.9999}) {
      Vec6 predicted, simulated;
      const Vec6 e = oracle22_error(team, d, twist_O, F_O, &predicted, &simulated);
      rel_err.push_back(e.cwiseAbs().maxCoeff() / std::max(1.0, predicted.cwiseAbs().maxCoeff()));
      std::printf(
          "oracle 22, N = %d, weld impedance %.4f: predicted [%.5f %.5f %.5f %.5f %.5f %.5f], MuJoCo "
          "[%.5f %.5f %.5f %.5f %.5f %.5f], rel error %.2e\n",
          n, d, predicted(0), predicted(1), predicted(2), predicted(3), predicted(4), predicted(5),
          simulated(0), simulated(1), simulated(2), simulated(3), simulated(4), simulated(5), rel_err.back());
    }
    // MuJoCo converges on ours as its welds stiffen: ~10x per step of (1 − d)/d.
    EXPECT_LT(rel_err[1], 0.3 * rel_err[0]) << "N = " << n;
    EXPECT_LT(rel_err[2], 0.3 * rel_err[1]) << "N = " << n;
    EXPECT_LT(rel_err[2], 1e-3) << "N = " << n;
  }
}

}  // namespace
}  // namespace tandem
