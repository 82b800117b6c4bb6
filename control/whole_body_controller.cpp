#include "control/whole_body_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dynamics/kinematics.hpp"
#include "dynamics/op_space.hpp"
#include "dynamics/sigma.hpp"

namespace tandem::control {
namespace {

void require_size(const VecX& v, int n, const char* what) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string("controller config: ") + what + " has " +
                                std::to_string(v.size()) + " entries, the model has " + std::to_string(n) +
                                " joints");
  }
}

}  // namespace

WholeBodyController::WholeBodyController(const dynamics::Model& model, const ControllerConfig& config)
    : model_(model), config_(config), ws_(model), filter_(config.force_filter_hz, config.dt_s) {
  const int n = model.n;
  require_size(config.q_nominal, n, "q_nominal");
  require_size(config.posture_kp, n, "posture_kp");
  require_size(config.posture_kv, n, "posture_kv");
  for (const Eigen::VectorXd* v :
       {&config.limits.q_min, &config.limits.q_max, &config.limits.qd_max, &config.limits.tau_max}) {
    if (v->size() != n) throw std::invalid_argument("controller config: joint limits must have n entries");
  }
  if (config.ee.body < 0)
    throw std::invalid_argument("controller config: operational frame not on a moving body");
  q0_ = config.q_nominal;
  qd_ref_ = VecX::Zero(n);
  qdd_ref_ = VecX::Zero(n);
  phi0_ = VecX::Zero(n);
  Gamma0_ = VecX::Zero(n);
  A_diag_ = VecX::Zero(n);
}

void WholeBodyController::set_force_task(const Mat3& R_world_task, const Vec6& motion_axes,
                                         const Vec6& f_desired_world) noexcept {
  Omega_ = motion_selection(R_world_task, motion_axes);
  Omega_bar_ = Mat6::Identity() - Omega_;
  f_desired_ = f_desired_world;
  force_task_ = true;
  // The integral belongs to one press; μ̂ is kept (the same tool on the same
  // surface, re-learnt within 0.2 s of sliding if not).
  force_integral_.reset();
}

void WholeBodyController::clear_force_task() noexcept {
  Omega_.setIdentity();
  Omega_bar_.setZero();
  f_desired_.setZero();
  force_task_ = false;
  force_integral_.reset();
  friction_ff_.reset();
  out_.mu_hat = 0.0;
  out_.F_friction.setZero();
  out_.F_force_integral.setZero();
}

dynamics::Status WholeBodyController::update(const RobotState& s, const TaskTarget& target,
                                             Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  (void)compute_dynamics(s);
  return compute_torque(s, target, tau);
}

dynamics::Status WholeBodyController::compute_dynamics(const RobotState& s) noexcept {
  out_.status = dynamics::operational_space(model_, ws_, config_.ee, s.q, s.qd, dynamics::Task::kPose);
  return out_.status;
}

dynamics::Status WholeBodyController::sense(const RobotState& s) noexcept {
  if (out_.status != dynamics::Status::kOk) return out_.status;
  const dynamics::TaskSpace& t = ws_.task;
  out_.R_world = ws_.T_world_frame.R;
  out_.p_world_m = ws_.T_world_frame.p;
  out_.xdot.noalias() = ws_.J * s.qd;
  out_.m_min = t.m_min;
  // Sensed wrench: remove the tool's weight, move to P (world orientation).
  if (s.wrench_valid) {
    const dynamics::Transform T_ws = dynamics::frame_pose(ws_, config_.sensor);
    const Vec3 f_tool_world(0.0, 0.0, config_.tool_mass_kg * dynamics::kGravity_m_s2);  // support of the tool
    Vec3 f = T_ws.R * s.wrench_sensor.tail<3>() - f_tool_world;
    Vec3 n_s = T_ws.R * s.wrench_sensor.head<3>() - (T_ws.R * config_.tool_com_sensor_m).cross(f_tool_world);
    Vec6 w;
    w.head<3>() = n_s + (T_ws.p - out_.p_world_m).cross(f);
    w.tail<3>() = f;
    out_.wrench_at_P = filter_.update(w);
  }
  return dynamics::Status::kOk;
}

dynamics::Status WholeBodyController::compute_torque(const RobotState& s, const TaskTarget& target,
                                                     Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  if (sense(s) != dynamics::Status::kOk) {
    tau.setZero();
    return out_.status;
  }
  const dynamics::TaskSpace& t = ws_.task;
  // Singularity response: scale the task gains down inside the margin.
  const double eps = 1.0 / model_.effective_mass_cap_kg;
  out_.gain_scale = std::clamp(t.m_min / (config_.singular_margin * eps), 0.2, 1.0);
  MotionGains g = config_.motion;
  g.kp_1_s2 *= out_.gain_scale;
  g.kv_1_s *= std::sqrt(out_.gain_scale);

  TaskState st;
  st.R_world = out_.R_world;
  st.p_world_m = out_.p_world_m;
  st.xdot = out_.xdot;
  out_.f_star = motion_command(target, st, g, &out_.pose_error);
  Vec6 F_force = Vec6::Zero();
  if (force_task_) {
    F_force = force_command(f_desired_, out_.wrench_at_P, out_.xdot, t.Lambda, Omega_bar_, config_.force);
    F_force +=
        force_integral_.update(f_desired_, out_.wrench_at_P, Omega_bar_, config_.force.ki_1_s, config_.dt_s);
    out_.F_force_integral = force_integral_.value();
  }
  Vec6 F_task = unified_task_force(t.Lambda, t.mu, t.p, Omega_, Omega_bar_, out_.f_star, F_force);
  if (force_task_) {
    F_task += friction_ff_.update(f_desired_, out_.wrench_at_P, out_.xdot, target.xdot, Omega_,
                                  config_.force.friction_ff, config_.dt_s);
    out_.mu_hat = friction_ff_.mu_hat();
    out_.F_friction = friction_ff_.value();
  }
  return apply_task_wrench(s, F_task, target.xdot.tail<3>(), target.xddot.tail<3>(), tau, target.xdot(2),
                           target.xddot(2));
}

dynamics::Status WholeBodyController::apply_task_wrench(const RobotState& s, const Vec6& F_task,
                                                        const Vec3& v_ref, const Vec3& a_ref,
                                                        Eigen::Ref<Eigen::VectorXd> tau, double w_ref_z_rad_s,
                                                        double dw_ref_z_rad_s2) noexcept {
  using dynamics::Status;
  const int n = model_.n;
  if (out_.status != Status::kOk) {
    tau.setZero();
    return out_.status;
  }
  const dynamics::TaskSpace& t = ws_.task;
  out_.F_task = F_task;
  // Coordination posture (THEORY 6.1).
  if (config_.base_feedforward && config_.base_yaw_feedforward) {
    const Eigen::Vector2d r(out_.p_world_m.x() - s.q(0), out_.p_world_m.y() - s.q(1));
    base_twist_feedforward(v_ref, a_ref, w_ref_z_rad_s, dw_ref_z_rad_s2, r, config_.base, qd_ref_, qdd_ref_);
  } else if (config_.base_feedforward) {
    base_feedforward(v_ref, a_ref, config_.base, qd_ref_, qdd_ref_);
  }
  if (config_.heading_pull && config_.wrist.body >= 0) {
    const dynamics::Transform T_ww = dynamics::frame_pose(ws_, config_.wrist);
    q0_(2) = base_heading_target(T_ww.p, s.q(0), s.q(1), s.q(2), config_.psi0_rad);
  }
  posture_acceleration(s.q, s.qd, q0_, qd_ref_, qdd_ref_, config_.posture_kp, config_.posture_kv, phi0_);
  posture_torque(ws_.A, phi0_, ws_.b, ws_.g, Gamma0_);
  task_torque(t.J, out_.F_task, t.Jbar, Gamma0_, tau);
  out_.posture_error_rad =
      (s.q.tail(n - config_.first_arm_joint) - config_.q_nominal.tail(n - config_.first_arm_joint)).norm();
  // A strided diagonal view would make Eigen::Ref copy into a heap temporary.
  A_diag_ = ws_.A.diagonal();
  out_.limits = apply_joint_limits(config_.limits, s.q, s.qd, A_diag_, tau);
  return Status::kOk;
}

void WholeBodyController::sigma_w(const Vec6& w, double& vehicle_arm, double& arm_alone) noexcept {
  const dynamics::VecT wv = w;
  vehicle_arm = dynamics::sigma_w(ws_.task.M_scaled, wv);
  if (dynamics::arm_inverse_inertia(model_, ws_, config_.first_arm_joint) == dynamics::Status::kOk) {
    arm_alone = dynamics::sigma_w(ws_.arm.M_scaled, wv);
  } else {
    arm_alone = 0.0;
  }
}

}  // namespace tandem::control
