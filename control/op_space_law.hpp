#pragma once
// Operational-space motion/force control law (THEORY.md 4.1-4.4, 3.2) and
// the vehicle/arm coordination posture (6.1), written against the
// quantities the dynamics library computes (Λ, μ, p, J, J̄, Nᵀ, A, b, g) so
// that it does not depend on how a Workspace stores them. All 6-vectors are
// angular first, world-aligned at the operational point P.
//
// Inputs are Eigen::Ref so fixed-size and fixed-capacity (Dynamic with a
// compile-time maximum) matrices pass without copies; nothing allocates.
#include <Eigen/Core>

namespace tandem::control {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using RefMat = Eigen::Ref<const Eigen::MatrixXd>;
using RefVec = Eigen::Ref<const Eigen::VectorXd>;
using OutVec = Eigen::Ref<Eigen::VectorXd>;

/// Gains of the motion task (per axis, angular first), THEORY 4.1.
struct MotionGains {
  Vec6 kp_1_s2 = Vec6::Constant(400.0);  ///< stiffness per unit mass
  Vec6 kv_1_s = Vec6::Constant(40.0);    ///< damping per unit mass
  double max_ang_accel_rad_s2 = 20.0;    ///< saturation of |f*_angular|
  double max_lin_accel_m_s2 = 10.0;      ///< saturation of |f*_linear|
};

/// Explicit force loop gains, THEORY 4.3 (defaults from its stability bound).
struct ForceGains {
  double kf = 0.2;           ///< dimensionless force-error gain
  double kvf_1_s = 100.0;    ///< damping on force-controlled axes
  double ki_1_s = 10.0;      ///< integral gain K_fi (contact_compensation.hpp); 0 = off
  double friction_ff = 1.0;  ///< share of the estimated Coulomb friction fed forward; 0 = off
};

/// Desired and measured task state (world, at P).
struct TaskState {
  Mat3 R_world = Mat3::Identity();
  Vec3 p_world_m = Vec3::Zero();
  Vec6 xdot = Vec6::Zero();  ///< [ω; ṗ]
};
struct TaskTarget {
  Mat3 R_world = Mat3::Identity();
  Vec3 p_world_m = Vec3::Zero();
  Vec6 xdot = Vec6::Zero();   ///< [ω_d; ṗ_d]
  Vec6 xddot = Vec6::Zero();  ///< [ω̇_d; p̈_d]
};

/// f* = ẍ_d + K_v (ẋ_d - ẋ) + K_p e(x_d, x), angular and linear parts
/// saturated separately (norm). Also returns the pose error e = [e_ω; e_p].
/// RT-safe.
[[nodiscard]] Vec6 motion_command(const TaskTarget& target, const TaskState& state, const MotionGains& gains,
                                  Vec6* pose_error = nullptr) noexcept;

/// Selection matrix Ω of THEORY 4.4 for force-controlled axes: `R_world_task`
/// is the compliance frame, `motion_axes` = σ per task axis (angular x,y,z,
/// linear x,y,z in that frame; 1 = motion, 0 = force). Ω̄ = I - Ω. RT-safe.
[[nodiscard]] Mat6 motion_selection(const Mat3& R_world_task, const Vec6& motion_axes) noexcept;

/// F_force' = f_d + K_f (f_d - f_s) - Λ K_vf Ω̄ ẋ (THEORY 4.3/4.4, in the
/// "Λ̂ Ω̄ K_vf ẋ" form): only the velocity along the force-controlled axes is
/// damped. The plain Λ K_vf ẋ would turn the tangential velocity of a wipe
/// (0.25 m/s) into a normal force through Λ's off-diagonal terms, tens of
/// newtons with K_vf = 100; measured in MuJoCo it drove the contact into a
/// bouncing limit cycle. Only the Ω̄ part of the result is used by
/// unified_task_force. RT-safe.
[[nodiscard]] Vec6 force_command(const Vec6& f_desired, const Vec6& f_sensed, const Vec6& xdot,
                                 const Eigen::Ref<const Mat6>& Lambda, const Mat6& Omega_bar,
                                 const ForceGains& gains) noexcept;

/// F = Λ Ω f* + Ω̄ F_force' + μ + p (THEORY 4.4). With Ω = I (Ω̄ = 0) this is
/// the pure motion law F = Λ f* + μ + p of 4.1. Ω̄ = I − Ω is passed in, not
/// recomputed: it changes only when the force task does. RT-safe.
[[nodiscard]] Vec6 unified_task_force(const Eigen::Ref<const Mat6>& Lambda, const Eigen::Ref<const Vec6>& mu,
                                      const Eigen::Ref<const Vec6>& p, const Mat6& Omega,
                                      const Mat6& Omega_bar, const Vec6& f_star,
                                      const Vec6& F_force) noexcept;

/// Γ = Jᵀ F + Nᵀ Γ₀ (THEORY 3.2) with the null-space projector N = I − J̄J,
/// evaluated as Γ = Jᵀ (F − J̄ᵀ Γ₀) + Γ₀: 2 n m multiply-adds, N never
/// formed (n² m). `tau` must have n rows. RT-safe.
void task_torque(const RefMat& J, const Vec6& F, const RefMat& Jbar, const RefVec& Gamma0,
                 OutVec tau) noexcept;

/// Coordination posture (THEORY 6.1): kp = K_p0 and kv = K_v0 diagonals
/// (base x, y stiffness 0), q̇_ref/q̈_ref the desired hand planar velocity and
/// acceleration on the base x, y entries (zero elsewhere).
/// φ₀ = q̈_ref + K_v0 (q̇_ref - q̇) + K_p0 (q₀ - q); all vectors n long, `phi0`
/// preallocated. RT-safe.
void posture_acceleration(const RefVec& q, const RefVec& qd, const RefVec& q0, const RefVec& qd_ref,
                          const RefVec& qdd_ref, const RefVec& kp, const RefVec& kv, OutVec phi0) noexcept;

/// Γ₀ = A φ₀ + b + g (full compensation; pass b = 0 for the cheaper form).
/// RT-safe.
void posture_torque(const RefMat& A, const RefVec& phi0, const RefVec& b, const RefVec& g,
                    OutVec Gamma0) noexcept;

/// First-order low-pass for a sensed wrench (THEORY 4.3: 30 Hz default),
/// discretized exactly for a fixed sample time.
class WrenchFilter {
 public:
  /// @param cutoff_hz first-order cutoff; <= 0 disables filtering.
  WrenchFilter(double cutoff_hz, double dt_s) noexcept { set_cutoff(cutoff_hz, dt_s); }
  /// A new cutoff from the next sample on; the filtered value is kept (no
  /// jump in the force loop). RT-safe.
  void set_cutoff(double cutoff_hz, double dt_s) noexcept;
  /// One sample. RT-safe.
  const Vec6& update(const Vec6& f) noexcept;
  void reset(const Vec6& f) noexcept { y_ = f; }
  [[nodiscard]] const Vec6& value() const noexcept { return y_; }

 private:
  double alpha_ = 1.0;
  Vec6 y_ = Vec6::Zero();
};

}  // namespace tandem::control
