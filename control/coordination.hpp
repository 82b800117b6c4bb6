#pragma once
// Vehicle/arm dynamic coordination (THEORY.md 6.1): the references of the
// null-space posture term that make the base follow the hand while the arm
// is pulled back to its nominal, well-conditioned posture.
#include <Eigen/Core>

namespace tandem::control {

/// Base limits that bound the feed-forward (THEORY 8.5 defaults).
struct BaseLimits {
  double max_speed_m_s = 1.0;
  double max_force_N = 300.0;
  double vehicle_mass_kg = 190.0;  ///< chassis + trunk + arm, for a_max = F_max / m
  double max_yaw_rate_rad_s = 1.5;
};

/// Base feed-forward of THEORY 6.1: q̇_ref, q̈_ref on the base x, y entries
/// are the desired hand planar velocity and acceleration, clamped (norm) to
/// the base speed and F_max/m. Other entries are left untouched (callers
/// zero them once). `qd_ref`, `qdd_ref` have n entries, base x, y at 0, 1.
/// RT-safe.
void base_feedforward(const Eigen::Vector3d& v_hand_desired_m_s, const Eigen::Vector3d& a_hand_desired_m_s2,
                      const BaseLimits& limits, Eigen::Ref<Eigen::VectorXd> qd_ref,
                      Eigen::Ref<Eigen::VectorXd> qdd_ref) noexcept;

/// The base feed-forward for a hand that also turns about the vertical:
/// the planar twist (ω_z, ṗ_xy) of the hand given to the whole vehicle as one
/// rigid body, so that the arm could stay frozen. With r = p_hand − p_base
/// (planar): v_b = ṗ − ω × r, a_b = p̈ − ω̇ × r + ω² r, θ̇_b = ω_z, θ̈_b = ω̇_z,
/// each clamped to the base limits. For ω = 0 this is base_feedforward().
/// Without it a turning hand leaves the base's yaw to the slow heading pull
/// and the arm twists by the whole turn (docs/control.md "Turning").
/// `qd_ref`, `qdd_ref`: n entries, base x, y, θ at 0, 1, 2. RT-safe.
void base_twist_feedforward(const Eigen::Vector3d& v_hand_desired_m_s,
                            const Eigen::Vector3d& a_hand_desired_m_s2, double w_hand_desired_rad_s,
                            double dw_hand_desired_rad_s2, const Eigen::Vector2d& r_base_hand_m,
                            const BaseLimits& limits, Eigen::Ref<Eigen::VectorXd> qd_ref,
                            Eigen::Ref<Eigen::VectorXd> qdd_ref) noexcept;

/// θ₀ = atan2(w_y - y_b, w_x - x_b) - ψ₀ (THEORY 6.1): the heading that puts
/// the wrist centre w at the arm's nominal azimuth ψ₀ in the vehicle frame,
/// unwrapped to the branch nearest the current heading θ_b so the posture
/// spring never turns the base the long way round. RT-safe.
[[nodiscard]] double base_heading_target(const Eigen::Vector3d& p_world_wrist, double x_base_m,
                                         double y_base_m, double theta_base_rad, double psi0_rad) noexcept;

/// Wraps an angle to (-π, π]. RT-safe.
[[nodiscard]] double wrap_angle(double a_rad) noexcept;

}  // namespace tandem::control
