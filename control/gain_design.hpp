#pragma once
// Second-order gain design (THEORY.md 4.1): k_p = ω_n², k_v = 2 ζ ω_n.

namespace tandem::control {

struct PdGains {
  double kp_1_s2 = 0.0;  ///< stiffness per unit mass, s^-2
  double kv_1_s = 0.0;   ///< damping per unit mass, s^-1
};

/// Gains for natural frequency omega_n_rad_s and damping ratio zeta
/// (1 = critically damped). RT-safe.
[[nodiscard]] PdGains design_pd(double omega_n_rad_s, double zeta) noexcept;

}  // namespace tandem::control
