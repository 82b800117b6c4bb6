#pragma once
// What the explicit force law of THEORY 4.3 leaves to a wipe with Coulomb
// friction, measured on the MuJoCo plant (docs/control.md "Friction"):
// - the friction force at the tip, through the arm's inertial coupling,
//   biases the normal force by ±1.3 N (μ = 0.4, 10 N) in the direction of
//   the stroke; K_f = 0.2 rejects only 1/(1 + K_f) of it. The optional
//   integral K_fi ∫(f_d − f_s) of 4.3 removes it.
// - the motion loop lags the stroke by μ f_n / (Λ K_p) ≈ 2.4 mm. Friction is
//   fed forward along the desired sliding direction, with μ estimated from
//   the sensor while the tip slides (|f_t| / f_n is the contact's μ then,
//   whatever the law commands), so no μ is configured and a stuck tip
//   (where |f_t| is whatever the law pushes) does not feed back.
#include "control/op_space_law.hpp"

namespace tandem::control {

/// K_fi ∫ Ω̄ (f_d − f_s) dt, integrated only in contact (the sensed force
/// along the force axes above a fifth of the desired: the free-space
/// approach would wind it up), fading out of contact, and clamped to half of
/// |f_d| per part (anti-windup). RT-safe.
class ForceIntegral {
 public:
  static constexpr double kReleaseTime_s = 0.1;  ///< decay out of contact
  void reset() noexcept { integral_.setZero(); }
  /// One cycle; returns the integral term (world at P, on the force axes).
  const Vec6& update(const Vec6& f_desired, const Vec6& f_sensed, const Mat6& Omega_bar, double ki_1_s,
                     double dt_s) noexcept;
  [[nodiscard]] const Vec6& value() const noexcept { return integral_; }

 private:
  Vec6 integral_ = Vec6::Zero();
};

/// Coulomb friction at the tool, estimated and fed forward (linear part of
/// the task wrench, on the motion axes). RT-safe.
class FrictionFeedForward {
 public:
  static constexpr double kSlideSpeed_m_s = 0.01;  ///< sliding above this: μ is observable
  static constexpr double kTimeConstant_s = 0.2;   ///< of the μ estimate
  static constexpr double kMuMax = 1.5;            ///< beyond any eraser or sponge

  void reset() noexcept {
    mu_hat_ = 0.0;
    force_.setZero();
  }
  /// One cycle. `xdot` the measured twist, `xdot_desired` the desired one,
  /// `fraction` the share of the estimate fed forward (0 = off). Returns the
  /// feed-forward wrench (world at P; zero angular part), zero out of
  /// contact (sensed normal force below a fifth of the desired).
  const Vec6& update(const Vec6& f_desired, const Vec6& f_sensed, const Vec6& xdot, const Vec6& xdot_desired,
                     const Mat6& Omega, double fraction, double dt_s) noexcept;
  [[nodiscard]] double mu_hat() const noexcept { return mu_hat_; }
  [[nodiscard]] const Vec6& value() const noexcept { return force_; }

 private:
  double mu_hat_ = 0.0;
  Vec6 force_ = Vec6::Zero();
};

}  // namespace tandem::control
