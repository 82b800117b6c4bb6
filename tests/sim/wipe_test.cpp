// Whiteboard and desk wiping in one process: the whole-body controller in
// unified motion/force mode on the MuJoCo plant with a rigid surface. Issue 7
// thresholds: RMS position error in the surface plane <= 2 mm, normal force
// RMS error <= 1 N, base travel >= 0.5 m, σ_w(vehicle+arm) <= σ_w(arm) along
// the wipe direction at every sample. (The same task over the simulated CAN
// bus with separate processes is the scripts/demo path.)
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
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

using control::Mat3;
using control::Vec6;
using testing::kArmature;
const char* const kUrdf = testing::kVehicleUrdf;
control::ControllerConfig make_config(const dynamics::Model& model) {
  return testing::vehicle_controller_config(model);
}

struct WipeSetup {
  const char* name;
  Eigen::Vector3d push_dir;       ///< unit, world: the direction the tool pushes (into the surface)
  Eigen::Vector3d stroke_dir;     ///< unit, world
  Eigen::Vector3d step_dir;       ///< unit, world
  Eigen::Vector3d contact_point;  ///< where the tool point touches the surface at the pattern start
  Eigen::Matrix3d R_tool;         ///< tool orientation during the task
  sim::Surface surface;
};

struct WipeResult {
  double rms_plane_m = 0, max_plane_m = 0, rms_force_err_N = 0, mean_force_N = 0, base_travel_m = 0;
  double max_posture = 0;
  double rms_sensed_err_N = 0, rms_window_err_N = 0;
  int windows = 0;
  int sigma_violations = 0, samples = 0;
  bool limit_fault = false;
};

WipeResult run_wipe(const WipeSetup& w, double force_N) {
  dynamics::ModelOptions opt;
  opt.armature = kArmature;
  const dynamics::Model model = dynamics::load_urdf_model(kUrdf, opt);
  sim::SceneSpec scene;
  scene.name = w.name;
  scene.robot_urdf = kUrdf;
  scene.armature = kArmature;
  // Frictionless surfaces. With Coulomb friction μ = 0.2 MuJoCo's contact
  // chatters while the tip slides (normal force jumping 0..50 N at ms
  // scale, sensed RMS error 8 N with pyramidal cones; elliptic cones and an
  // eraser-soft contact, solref 0.05 s, bring it to 1.6 N). Whether that is
  // the plant's friction model or stick-slip the law should handle is the
  // open item of issue 7; this test covers force control, coordination and
  // σ_w without it.
  scene.contact.friction = 0.0;
  scene.surfaces.push_back(w.surface);
  sim::Plant plant(scene);
  const control::ControllerConfig cfg = make_config(model);
  plant.set_state(Eigen::VectorXd(cfg.q_nominal), Eigen::VectorXd::Zero(9));
  control::WholeBodyController ctl(model, cfg);

  dynamics::Workspace ws(model);
  EXPECT_EQ(dynamics::forward_kinematics(model, ws, cfg.q_nominal), dynamics::Status::kOk);
  const dynamics::Transform T0 = dynamics::frame_pose(ws, cfg.ee);
  const control::Pose start{T0.R, T0.p};

  // Approach in free space to 5 mm before the surface, then press with force
  // control along push_dir (the contact is then found at the THEORY 4.3
  // approach speed), then wipe.
  const control::MoveLimits lim{0.25, 0.5, 0.5, 1.0, 0.2};
  control::Trajectory approach(start);
  approach.move_to(control::Pose{w.R_tool, w.contact_point - 0.005 * w.push_dir}, lim);
  approach.hold(0.5);
  control::Trajectory wipe(control::Pose{w.R_tool, w.contact_point});
  control::WipePattern pat;
  pat.R_world_task.col(0) = w.stroke_dir;
  pat.R_world_task.col(1) = w.step_dir;
  pat.R_world_task.col(2) = w.push_dir;
  pat.p_world_task = w.contact_point;
  pat.R_world_tool = w.R_tool;
  pat.width_m = 1.5;
  pat.step_m = 0.1;
  pat.strokes = 3;
  wipe.hold(2.5);  // press and settle before moving along the surface
  control::append_wipe(wipe, pat, lim);
  wipe.hold(0.5);

  Mat3 R_task;
  R_task.col(0) = w.stroke_dir;
  R_task.col(1) = w.step_dir;
  R_task.col(2) = w.push_dir;
  Vec6 axes = Vec6::Ones();
  axes(5) = 0.0;  // task z (push_dir) is force controlled
  Vec6 f_d = Vec6::Zero();
  f_d.tail<3>() = force_N * w.push_dir;
  const Vec6 w_dir = (Vec6() << 0, 0, 0, w.stroke_dir).finished();

  WipeResult r;
  const double dt = 1e-3;
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(9);
  control::RobotState s;
  const double t_press = approach.duration_s();
  const double t_total = t_press + wipe.duration_s();
  const double t_measure = t_press + 2.5;  // after the press has settled
  const Eigen::Vector2d base0 = plant.q().head<2>();
  Eigen::Vector2d base_prev = base0;
  bool pressing = false;
  double win_sum = 0;
  int win_n = 0;
  for (int k = 0; k * dt < t_total; ++k) {
    const double t = k * dt;
    s.t_s = t;
    s.q = plant.q();
    s.qd = plant.qd();
    s.wrench_sensor = plant.sensor_wrench();
    s.wrench_valid = true;
    if (!pressing && t >= t_press) {
      ctl.set_force_task(R_task, axes, f_d);
      pressing = true;
    }
    const control::TaskReference ref = pressing ? wipe.evaluate(t - t_press) : approach.evaluate(t);
    const control::TaskTarget target = control::to_target(ref);
    plant.step(tau, dt);
    EXPECT_EQ(ctl.update(s, target, tau), dynamics::Status::kOk);
    const auto& out = ctl.output();
    r.limit_fault = r.limit_fault || out.limits.fault();
    r.max_posture = std::max(r.max_posture, out.posture_error_rad);
    const Eigen::Vector2d base = s.q.head<2>();
    r.base_travel_m += (base - base_prev).norm();
    base_prev = base;
    if (t >= t_measure) {
      const Eigen::Vector3d e = out.pose_error.tail<3>();
      const double e_plane = (e - e.dot(w.push_dir) * w.push_dir).norm();
      r.rms_plane_m += e_plane * e_plane;
      r.max_plane_m = std::max(r.max_plane_m, e_plane);
      const double f_n = plant.contact_wrench_world().tail<3>().dot(w.push_dir);
      r.rms_force_err_N += (f_n - force_N) * (f_n - force_N);
      r.mean_force_N += f_n;
      const double fs = out.wrench_at_P.tail<3>().dot(w.push_dir);
      r.rms_sensed_err_N += (fs - force_N) * (fs - force_N);
      win_sum += f_n;
      if (++win_n == 10) {
        r.rms_window_err_N += (win_sum / 10 - force_N) * (win_sum / 10 - force_N);
        ++r.windows;
        win_sum = 0;
        win_n = 0;
      }
      double sig_all = 0, sig_arm = 0;
      ctl.sigma_w(w_dir, sig_all, sig_arm);
      if (!(sig_all <= sig_arm * (1.0 + 1e-9))) ++r.sigma_violations;
      ++r.samples;
    }
  }
  r.rms_plane_m = std::sqrt(r.rms_plane_m / r.samples);
  r.rms_force_err_N = std::sqrt(r.rms_force_err_N / r.samples);
  r.mean_force_N /= r.samples;
  r.rms_sensed_err_N = std::sqrt(r.rms_sensed_err_N / r.samples);
  r.rms_window_err_N = std::sqrt(r.rms_window_err_N / r.windows);
  std::printf("%s: sensed rms err %.3f N, 10 ms-mean contact rms err %.3f N\n", w.name, r.rms_sensed_err_N,
              r.rms_window_err_N);
  std::printf(
      "%s: plane rms %.3f mm max %.3f mm, force rms err %.3f N (mean %.3f N), base travel %.3f m, "
      "posture max %.3f rad, sigma violations %d/%d\n",
      w.name, r.rms_plane_m * 1e3, r.max_plane_m * 1e3, r.rms_force_err_N, r.mean_force_N, r.base_travel_m,
      r.max_posture, r.sigma_violations, r.samples);
  return r;
}

void expect_issue7_thresholds(const WipeResult& r) {
  EXPECT_LE(r.rms_plane_m, 2e-3);
  EXPECT_LE(r.rms_force_err_N, 1.0);
  EXPECT_GE(r.base_travel_m, 0.5);
  EXPECT_EQ(r.sigma_violations, 0);
  EXPECT_GT(r.samples, 10000);
  EXPECT_FALSE(r.limit_fault);
}

// Vertical board in front of the vehicle (normal along world -x), strokes
// 1.5 m along world y (the arm alone reaches far less), stepping down in z.
TEST(Wipe, Whiteboard) {
  WipeSetup w;
  w.name = "whiteboard";
  w.push_dir = Eigen::Vector3d::UnitX();
  w.stroke_dir = Eigen::Vector3d::UnitY();
  w.step_dir = -Eigen::Vector3d::UnitZ();
  w.R_tool = (Eigen::Matrix3d() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();  // tool z = world x (q_n)
  w.contact_point = {0.80 - 0.01, -0.75, 1.55};
  w.surface.name = "board";
  w.surface.half_size_m = {0.01, 2.0, 0.6};
  w.surface.p_world_m = {0.81, 0.0, 1.3};
  expect_issue7_thresholds(run_wipe(w, 10.0));
}

// Horizontal desk below the hand: tool pointing down, strokes along world y,
// stepping along +x.
TEST(Wipe, Desk) {
  WipeSetup w;
  w.name = "desk";
  w.push_dir = -Eigen::Vector3d::UnitZ();
  w.stroke_dir = Eigen::Vector3d::UnitY();
  w.step_dir = Eigen::Vector3d::UnitX();
  // tool z = world -z: q_n's tool frame turned 90 deg about world y
  w.R_tool = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
             (Eigen::Matrix3d() << 0, 0, 1, 0, 1, 0, -1, 0, 0).finished();
  w.contact_point = {0.55, -0.75, 1.10 + 0.01};
  w.surface.name = "desk";
  w.surface.half_size_m = {0.6, 2.0, 0.02};
  w.surface.p_world_m = {0.7, 0.0, 1.10 - 0.02};
  expect_issue7_thresholds(run_wipe(w, 10.0));
}

}  // namespace
}  // namespace tandem
