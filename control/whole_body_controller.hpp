#pragma once
// The per-vehicle controller of [K96]: one operational-space task on the
// whole vehicle+arm, base and arm joints alike (motion, or unified motion/force with the wrist
// sensor), with the dynamic vehicle/arm coordination of THEORY.md 6.1 in the
// null space, joint limits last. Called once per cycle as
// update(state, target) -> torques (STYLE.md 10); it owns its dynamics
// Workspace and allocates nothing after construction.
#include <Eigen/Core>
#include <cstdint>

#include "control/contact_compensation.hpp"
#include "control/coordination.hpp"
#include "control/joint_limits.hpp"
#include "control/op_space_law.hpp"
#include "dynamics/model.hpp"
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::control {

using dynamics::VecX;

/// What the controller needs of the robot each cycle: a view onto the
/// caller's joint arrays (robot/'s flat RobotState, a test's vectors), read
/// in place through Eigen::Ref and built per cycle. Bind it to storage that
/// outlives the call (an lvalue vector or an Eigen::Map), never to a
/// temporary vector: the view would outlive it.
struct RobotState {
  double t_s = 0.0;
  Eigen::Ref<const Eigen::VectorXd> q;   ///< n, rad / m
  Eigen::Ref<const Eigen::VectorXd> qd;  ///< n
  Vec6 wrench_sensor = Vec6::Zero();     ///< F/T reading in the sensor frame S, angular first, tared
  bool wrench_valid = false;
};

struct ControllerConfig {
  MotionGains motion;
  ForceGains force;
  double force_filter_hz = 30.0;
  double dt_s = 1e-3;
  // coordination (THEORY 6.1)
  VecX q_nominal;   ///< q₀ (base x, y entries unused)
  VecX posture_kp;  ///< K_p0 diagonal
  VecX posture_kv;  ///< K_v0 diagonal
  bool base_feedforward = true;
  /// With base_feedforward: the hand's yaw too (base_twist_feedforward), so a
  /// turning hand turns the base; false: the translation only (THEORY 6.1 as
  /// written).
  bool base_yaw_feedforward = true;
  bool heading_pull = true;  ///< θ₀ from the wrist centre; false: k_θ acts on q₀(θ) as given
  double psi0_rad = -0.245;  ///< nominal azimuth of the wrist centre in B
  int first_arm_joint = 3;   ///< joints before it are the base (x, y, θ)
  BaseLimits base;
  JointLimits limits;
  // frames
  dynamics::OpFrame ee;      ///< operational frame E (origin = P)
  dynamics::OpFrame sensor;  ///< F/T sensor frame S
  dynamics::OpFrame wrist;   ///< wrist centre (for θ₀)
  // tool beyond the sensor, for gravity compensation of the reading
  double tool_mass_kg = 0.0;
  Vec3 tool_com_sensor_m = Vec3::Zero();
  /// Near a singularity (m_min below this multiple of ε = 1/M_max) the task
  /// gains are scaled down in proportion, so the damped Λ is not asked for
  /// large accelerations along a direction it cannot deliver.
  double singular_margin = 2.0;
};

/// Telemetry of one cycle.
struct ControllerOutput {
  Vec6 pose_error = Vec6::Zero();  ///< [e_ω; e_p], world
  Vec6 f_star = Vec6::Zero();
  Vec6 F_task = Vec6::Zero();
  Vec6 wrench_at_P = Vec6::Zero();  ///< filtered, gravity-compensated, robot on environment, world at P
  Vec3 p_world_m = Vec3::Zero();
  Mat3 R_world = Mat3::Identity();
  Vec6 xdot = Vec6::Zero();
  double m_min = 0.0;                    ///< task conditioning (1/kg)
  double gain_scale = 1.0;               ///< singularity response (1 = none)
  double posture_error_rad = 0.0;        ///< |q_arm - q_arm,nom|
  double mu_hat = 0.0;                   ///< tool friction estimated while sliding (force task)
  Vec6 F_friction = Vec6::Zero();        ///< friction feed-forward in F_task, world at P
  Vec6 F_force_integral = Vec6::Zero();  ///< K_fi ∫ Ω̄ (f_d − f_s) in F_task
  LimitReport limits;
  dynamics::Status status = dynamics::Status::kOk;
};

class WholeBodyController {
 public:
  /// @throws std::invalid_argument if config sizes do not match the model.
  WholeBodyController(const dynamics::Model& model, const ControllerConfig& config);
  WholeBodyController(const WholeBodyController&) = delete;
  WholeBodyController& operator=(const WholeBodyController&) = delete;

  /// Force-controlled axes (THEORY 4.4): `motion_axes` σ per axis of the
  /// compliance frame (1 motion, 0 force), desired wrench f_d in W at P
  /// (robot on environment). Call between cycles. RT-safe.
  void set_force_task(const Mat3& R_world_task, const Vec6& motion_axes,
                      const Vec6& f_desired_world) noexcept;
  /// Back to pure motion control on every axis. RT-safe.
  void clear_force_task() noexcept;
  /// Replace the gains between cycles (from the gains mailbox). RT-safe.
  void set_motion_gains(const MotionGains& g) noexcept { config_.motion = g; }
  void set_force_gains(const ForceGains& g) noexcept { config_.force = g; }
  /// The sensed wrench's low-pass cut-off, from the next sample. RT-safe.
  void set_force_filter_hz(double hz) noexcept {
    config_.force_filter_hz = hz;
    filter_.set_cutoff(hz, config_.dt_s);
  }
  [[nodiscard]] const ControllerConfig& config() const noexcept { return config_; }
  /// Null-space posture gains K_p0, K_v0 (n entries each). RT-safe.
  void set_posture_gains(const VecX& kp, const VecX& kv) noexcept {
    config_.posture_kp = kp;
    config_.posture_kv = kv;
  }

  /// One cycle: Γ into `tau_out` (n). Returns the status of the dynamics;
  /// on error tau_out is zero. RT-safe. The same as compute_dynamics()
  /// followed by compute_torque().
  [[nodiscard]] dynamics::Status update(const RobotState& state, const TaskTarget& target,
                                        Eigen::Ref<Eigen::VectorXd> tau_out) noexcept;
  /// The cycle's dynamics at the measured state: the operational-space
  /// bundle (A, b, g, J, Λ, μ, p, J̄) at the task frame. RT-safe. Split from
  /// the law so that the cycle can time the two apart.
  [[nodiscard]] dynamics::Status compute_dynamics(const RobotState& state) noexcept;
  /// The law on the dynamics of the last compute_dynamics() (same state):
  /// Γ into `tau_out`. On a failed compute_dynamics() it returns that status
  /// and tau_out is zero. RT-safe.
  [[nodiscard]] dynamics::Status compute_torque(const RobotState& state, const TaskTarget& target,
                                                Eigen::Ref<Eigen::VectorXd> tau_out) noexcept;

  /// compute_torque() in two halves, for a task wrench computed elsewhere
  /// (a cooperative grasp law, cooperation/): sense() fills the output's
  /// pose, twist, m_min and the filtered sensed wrench at P from the
  /// dynamics of the last compute_dynamics(); apply_task_wrench() then
  /// takes F (world at P) for the task and adds the coordination posture in
  /// its null space (v_ref, a_ref: the desired planar velocity and
  /// acceleration of P, for the base feed-forward) and the joint limits.
  /// compute_torque() is sense(), the motion/force law, apply_task_wrench().
  /// Both return the dynamics' status (tau_out zero on error). RT-safe.
  [[nodiscard]] dynamics::Status sense(const RobotState& state) noexcept;
  /// `w_ref_z`, `dw_ref_z`: the desired yaw rate and acceleration of P
  /// (world z), for the yaw feed-forward.
  [[nodiscard]] dynamics::Status apply_task_wrench(const RobotState& state, const Vec6& F_task,
                                                   const Vec3& v_ref_m_s, const Vec3& a_ref_m_s2,
                                                   Eigen::Ref<Eigen::VectorXd> tau_out,
                                                   double w_ref_z_rad_s = 0.0,
                                                   double dw_ref_z_rad_s2 = 0.0) noexcept;

  [[nodiscard]] const ControllerOutput& output() const noexcept { return out_; }
  /// σ_w of the whole vehicle+arm and of the arm alone (base locked) at the
  /// last update, along a unit task direction w (angular first, ℓ-scaled
  /// coordinates as THEORY 5). Computes the arm quantities on demand. RT-safe.
  void sigma_w(const Vec6& w, double& vehicle_arm, double& arm_alone) noexcept;
  [[nodiscard]] const dynamics::Workspace& workspace() const noexcept { return ws_; }

 private:
  const dynamics::Model& model_;
  ControllerConfig config_;
  dynamics::Workspace ws_;
  WrenchFilter filter_;
  ControllerOutput out_;
  Mat6 Omega_ = Mat6::Identity();
  Mat6 Omega_bar_ = Mat6::Zero();  ///< I − Ω, set with the force task
  Vec6 f_desired_ = Vec6::Zero();
  bool force_task_ = false;
  ForceIntegral force_integral_;
  FrictionFeedForward friction_ff_;
  VecX q0_, qd_ref_, qdd_ref_, phi0_, Gamma0_, A_diag_;
};

}  // namespace tandem::control
