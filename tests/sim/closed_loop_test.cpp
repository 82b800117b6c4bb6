// Closed loop in one process: the whole-body controller (our dynamics) on a
// MuJoCo plant (MuJoCo's own import of the same URDF), 1 kHz, with the
// measurement one cycle old, as it is behind the CAN bus. The process-level
// version over the simulated CAN bus is tests/integration (issue 7).
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "control/task_plan.hpp"
#include "control/trajectory.hpp"
#include "control/whole_body_controller.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/urdf/urdf_model.hpp"
#include "sim/plant.hpp"
#include "tests/sim/vehicle_fixture.hpp"

namespace tandem {
namespace {

using testing::kArmature;
const char* const kUrdf = testing::kVehicleUrdf;
control::ControllerConfig default_config(const dynamics::Model& model) {
  return testing::vehicle_controller_config(model);
}

struct RunStats {
  double rms_pos_m = 0, max_pos_m = 0, rms_ang_rad = 0, max_posture = 0;
  double final_posture = 0, final_pos_m = 0, max_ang_rad = 0;
  bool limit_fault = false;
};

/// A push on the hand: `force_N` (world) on the tool body during [from_s, from_s + for_s).
struct Push {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  double from_s = 0, for_s = 0;
};

using Reference = std::function<control::TaskReference(double)>;

// Runs `ref` for duration_s, collecting errors after settle_s.
RunStats run(const dynamics::Model& model, sim::Plant& plant, control::WholeBodyController& ctl,
             const Reference& ref_at, double duration_s, double settle_s, const Push& push = {}) {
  RunStats r;
  const double dt = 1e-3;
  const int steps = static_cast<int>(duration_s / dt);
  const int tool = mj_name2id(plant.model(), mjOBJ_BODY, "tool");
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.n);
  Eigen::VectorXd q, qd;  // the measured state the controller's view reads
  int count = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    q = plant.q();  // measured at the start of the cycle ...
    qd = plant.qd();
    const control::RobotState s{t, q, qd};
    const control::TaskReference ref = ref_at(t);
    const control::TaskTarget target = control::to_target(ref);
    const bool pushing = t >= push.from_s && t < push.from_s + push.for_s;
    for (int i = 0; i < 3; ++i) plant.data()->xfrc_applied[6 * tool + i] = pushing ? push.force_N(i) : 0.0;
    plant.step(tau, dt);  // ... while the previous command acts for this cycle
    EXPECT_EQ(ctl.update(s, target, tau), dynamics::Status::kOk);
    const auto& out = ctl.output();
    r.limit_fault = r.limit_fault || out.limits.fault();
    r.max_posture = std::max(r.max_posture, out.posture_error_rad);
    if (t >= settle_s) {
      r.rms_pos_m += out.pose_error.tail<3>().squaredNorm();
      r.rms_ang_rad += out.pose_error.head<3>().squaredNorm();
      r.max_pos_m = std::max(r.max_pos_m, out.pose_error.tail<3>().norm());
      r.max_ang_rad = std::max(r.max_ang_rad, out.pose_error.head<3>().norm());
      ++count;
    }
    r.final_posture = out.posture_error_rad;
    r.final_pos_m = out.pose_error.tail<3>().norm();
  }
  r.rms_pos_m = std::sqrt(r.rms_pos_m / count);
  r.rms_ang_rad = std::sqrt(r.rms_ang_rad / count);
  return r;
}

RunStats run(const dynamics::Model& model, sim::Plant& plant, control::WholeBodyController& ctl,
             const control::Trajectory& traj, double hold_s, double settle_s, const Push& push = {}) {
  return run(
      model, plant, ctl, [&traj](double t) { return traj.evaluate(t); }, traj.duration_s() + hold_s, settle_s,
      push);
}

control::Pose pose_of(const dynamics::Model& model, const dynamics::VecX& q) {
  dynamics::Workspace ws(model);
  EXPECT_EQ(dynamics::forward_kinematics(model, ws, q), dynamics::Status::kOk);
  const dynamics::Transform T = dynamics::frame_pose(ws, model.frame("tool"));
  return control::Pose{T.R, T.p};
}

/// Model (our dynamics), plant (MuJoCo) at q_n, controller and start pose.
/// The base feed-forward of THEORY 6.1: off (the "previous" law), of the
/// hand's translation only (as THEORY writes it), of its planar twist (shipped).
enum class FeedForward { kOff, kTranslation, kTwist };

struct Rig {
  explicit Rig(const sim::Mismatch& mismatch = {}, FeedForward ff = FeedForward::kTwist)
      : model(dynamics::load_urdf_model(kUrdf, options())),
        plant(scene(mismatch)),
        ctl(model, config(model, ff)) {
    const dynamics::VecX q0 = default_config(model).q_nominal;
    plant.set_state(Eigen::VectorXd(q0), Eigen::VectorXd::Zero(9));
    start = pose_of(model, q0);
  }
  static dynamics::ModelOptions options() {
    dynamics::ModelOptions opt;
    opt.armature = kArmature;
    return opt;
  }
  static control::ControllerConfig config(const dynamics::Model& m, FeedForward ff) {
    control::ControllerConfig c = default_config(m);
    c.base_feedforward = ff != FeedForward::kOff;
    c.base_yaw_feedforward = ff == FeedForward::kTwist;
    return c;
  }
  static sim::SceneSpec scene(const sim::Mismatch& mismatch) {
    sim::SceneSpec s;
    s.robot_urdf = kUrdf;
    s.armature = kArmature;
    s.mismatch = mismatch;
    return s;
  }
  dynamics::Model model;
  sim::Plant plant;
  control::WholeBodyController ctl;
  control::Pose start;
};

// Issue 7 "reach": point-to-point in free space; RMS position error <= 2 mm
// and orientation <= 0.5 deg after settling, no limit violated.
TEST(ClosedLoop, ReachInFreeSpace) {
  Rig rig;
  const control::Pose start = rig.start;
  control::Pose goal = start;
  goal.p_world = start.p_world + Eigen::Vector3d(0.25, 0.30, -0.15);
  goal.R_world = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() * start.R_world;
  control::Trajectory traj(start);
  traj.move_to(goal, 2.5);
  const RunStats r = run(rig.model, rig.plant, rig.ctl, traj, 2.0, traj.duration_s() + 0.5);
  EXPECT_LE(r.rms_pos_m, 2e-3);
  EXPECT_LE(r.rms_ang_rad, 0.5 * std::numbers::pi / 180.0);
  EXPECT_FALSE(r.limit_fault);
  RecordProperty("rms_pos_mm", std::to_string(r.rms_pos_m * 1e3));
  std::printf("reach: rms pos %.3f mm (max %.3f), rms ang %.4f deg, max posture dev %.3f rad\n",
              r.rms_pos_m * 1e3, r.max_pos_m * 1e3, r.rms_ang_rad * 180 / std::numbers::pi, r.max_posture);
}

// THEORY test 28 flavour: the hand moves 1.5 m sideways; the base follows
// and the arm stays near its nominal posture.
TEST(ClosedLoop, BaseFollowsHandSideways) {
  Rig rig;
  const control::Pose start = rig.start;
  control::Pose goal = start;
  goal.p_world.y() += 1.5;
  control::Trajectory traj(start);
  traj.move_to(goal, 9.4);  // peak 0.3 m/s
  const RunStats r = run(rig.model, rig.plant, rig.ctl, traj, 2.0, 0.0);
  const Eigen::VectorXd q = rig.plant.q();
  std::printf("sideways: base y %.4f m, hand rms %.3f mm max %.3f mm, max posture dev %.4f rad\n", q(1),
              r.rms_pos_m * 1e3, r.max_pos_m * 1e3, r.max_posture);
  EXPECT_NEAR(q(1), 1.5, 0.01);
  EXPECT_LT(r.max_posture, 0.05);
  EXPECT_LT(r.max_pos_m, 1e-3);
  EXPECT_FALSE(r.limit_fault);
}

// THEORY test 28 as written, the push included: the same move, and 20 N
// along world x on the hand for 0.2 s mid-move (t = 4 s, armature on). The
// hand is knocked off its path and comes back; the posture returns within
// 0.05 rad and the base still ends within 1 cm of its goal.
TEST(ClosedLoop, Test28PushMidMoveDecays) {
  Rig rig;
  control::Pose goal = rig.start;
  goal.p_world.y() += 1.5;
  control::Trajectory traj(rig.start);
  traj.move_to(goal, 9.4);
  const RunStats r = run(rig.model, rig.plant, rig.ctl, traj, 2.0, 0.0, Push{{20.0, 0.0, 0.0}, 4.0, 0.2});
  const Eigen::VectorXd q = rig.plant.q();
  std::printf(
      "test 28 push: hand max %.3f mm, at the end %.4f mm; posture max %.4f rad, at the end %.5f rad; base y "
      "%.4f m\n",
      r.max_pos_m * 1e3, r.final_pos_m * 1e3, r.max_posture, r.final_posture, q(1));
  EXPECT_GT(r.max_pos_m, 1e-3);  // the push did knock the hand off its path
  EXPECT_LT(r.max_pos_m, 15e-3);
  EXPECT_LT(r.final_pos_m, 1e-3);
  EXPECT_LT(r.final_posture, 0.05);
  EXPECT_NEAR(q(1), 1.5, 0.01);
  EXPECT_FALSE(r.limit_fault);
}

// What the coordination strategy buys (THEORY 6.1): the same sideways move
// with the base feed-forward off (q̇_ref = q̈_ref = 0, the "previous" law).
// The hand tracks either way (the task is decoupled from the null space);
// without the feed-forward the arm stretches and the base lags far behind.
TEST(ClosedLoop, BaseFeedForwardOffStretchesTheArm) {
  RunStats with, without;
  double lag_with = 0, lag_without = 0;
  for (const bool ff : {true, false}) {
    Rig rig({}, ff ? FeedForward::kTwist : FeedForward::kOff);
    control::Pose goal = rig.start;
    goal.p_world.y() += 1.5;
    control::Trajectory traj(rig.start);
    traj.move_to(goal, 9.4);
    (ff ? with : without) = run(rig.model, rig.plant, rig.ctl, traj, 2.0, 0.0);
    (ff ? lag_with : lag_without) = std::abs(1.5 - rig.plant.q()(1));
  }
  std::printf(
      "feed-forward on / off: hand max %.3f / %.3f mm, posture max %.4f / %.3f rad, base lag at the end %.4f "
      "/ "
      "%.3f m\n",
      with.max_pos_m * 1e3, without.max_pos_m * 1e3, with.max_posture, without.max_posture, lag_with,
      lag_without);
  EXPECT_LT(with.max_pos_m, 1e-3);
  EXPECT_LT(without.max_pos_m, 5e-3);
  EXPECT_GT(without.max_posture, 10.0 * with.max_posture);
  EXPECT_GT(lag_without, 0.1);
  EXPECT_LT(lag_with, 0.01);
}

// A turning task: the hand goes a quarter circle around a point 1 m to its
// left while it turns with it (the tool keeps its bearing to the centre),
// like a vehicle carrying a tray round a corner, then holds 6 s. THEORY 6.1's
// feed-forward of the hand's translation alone moves the base along the
// hand's arc without turning it, and the slow heading pull does not make up
// for it: the arm twists by the whole turn. Giving the base the hand's
// planar twist (control::base_twist_feedforward, shipped) turns the base
// with the hand and keeps the arm at q_n.
TEST(ClosedLoop, BaseYawsToFollowATurningHand) {
  struct Case {
    const char* name;
    FeedForward ff;
    RunStats r;
    double yaw = 0;
  };
  Case cases[] = {{"twist (shipped)", FeedForward::kTwist, {}, 0},
                  {"translation only", FeedForward::kTranslation, {}, 0},
                  {"off", FeedForward::kOff, {}, 0}};
  const double T = 12.0, turn = std::numbers::pi / 2;
  for (Case& c : cases) {
    Rig rig({}, c.ff);
    const control::Pose start = rig.start;
    const Eigen::Vector3d centre = start.p_world + Eigen::Vector3d(0.0, 1.0, 0.0);
    const Reference arc = [&](double t) {
      const double s = std::clamp(t / T, 0.0, 1.0);
      const double phi = turn * s * s * s * (10 - 15 * s + 6 * s * s);  // minimum jerk
      const double dphi = t < T ? turn * 30 * s * s * (1 - s) * (1 - s) / T : 0.0;
      const double ddphi = t < T ? turn * 60 * s * (1 - s) * (1 - 2 * s) / (T * T) : 0.0;
      const Eigen::Matrix3d Rz = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Vector3d r = Rz * (start.p_world - centre);
      const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
      control::TaskReference ref;
      ref.pose.p_world = centre + r;
      ref.pose.R_world = Rz * start.R_world;
      ref.omega_rad_s = dphi * z;
      ref.domega_rad_s2 = ddphi * z;
      ref.v_m_s = dphi * z.cross(r);
      ref.a_m_s2 = ddphi * z.cross(r) + dphi * dphi * z.cross(z.cross(r));
      return ref;
    };
    c.r = run(rig.model, rig.plant, rig.ctl, arc, T + 6.0, 0.0);
    c.yaw = rig.plant.q()(2);
    std::printf(
        "turning hand, base feed-forward %s: base yaw %.3f rad (hand turned %.3f), hand max %.3f mm, "
        "orientation max %.3f deg, posture max %.3f rad, at the end %.4f rad\n",
        c.name, c.yaw, turn, c.r.max_pos_m * 1e3, c.r.max_ang_rad * 180 / std::numbers::pi, c.r.max_posture,
        c.r.final_posture);
    EXPECT_LT(c.r.max_pos_m, 2e-3) << c.name;  // the task is decoupled from the null space in every case
    EXPECT_FALSE(c.r.limit_fault) << c.name;
  }
  const Case& twist = cases[0];
  EXPECT_NEAR(twist.yaw, turn, 0.02);
  EXPECT_LT(twist.r.max_posture, 0.05);
  const Case& translation = cases[1];
  EXPECT_GT(translation.r.final_posture, 20.0 * twist.r.max_posture);
  EXPECT_LT(translation.yaw, 0.5 * turn);
}

}  // namespace
}  // namespace tandem

namespace tandem {
namespace {

// Model error the controller does not know: +20 % on every arm link's mass
// and inertia and a 0.5 kg payload at the tool (20 % of a PUMA 560's rated
// 2.5 kg). The loop must stay stable with a bounded error. The gravity
// model error at the hand is roughly 10-15 N; against the task stiffness
// K_p·Λ ≈ 400 s⁻² × 3-4 kg along the worst axis that is 7-10 mm (measured:
// 7.3 mm RMS, 8.0 mm max, 0.97 deg), so the bound is 10 mm / 1.5 deg; a PD
// task law has no integral action to remove it (THEORY 10 test 26 accepts
// 5 mm for ±10 %; this case is twice that).
TEST(ClosedLoop, ReachWithUnknownPayloadStaysBounded) {
  sim::Mismatch mismatch;
  mismatch.payload_kg = 0.5;
  mismatch.link_mass_scale = 1.2;
  Rig rig(mismatch);
  const control::Pose start = rig.start;
  control::Pose goal = start;
  goal.p_world = start.p_world + Eigen::Vector3d(0.25, 0.30, -0.15);
  control::Trajectory traj(start);
  traj.move_to(goal, 2.5);
  const RunStats r = run(rig.model, rig.plant, rig.ctl, traj, 3.0, 0.0);
  std::printf("mismatch: rms pos %.3f mm (max %.3f), rms ang %.4f deg, max posture dev %.3f rad\n",
              r.rms_pos_m * 1e3, r.max_pos_m * 1e3, r.rms_ang_rad * 180 / std::numbers::pi, r.max_posture);
  EXPECT_LE(r.max_pos_m, 10e-3);
  EXPECT_LE(r.rms_ang_rad, 1.5 * std::numbers::pi / 180.0);
  EXPECT_FALSE(r.limit_fault);
}

}  // namespace
}  // namespace tandem
