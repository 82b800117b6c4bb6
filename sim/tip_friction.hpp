#pragma once
// Coulomb friction of the tool tip on a surface as an elasto-plastic
// bristle (a spring in series with a Coulomb slider): the tip sticks while
// the spring force stays inside μ f_n and slides at the cone's edge
// otherwise. MuJoCo's own contact friction is not used for the tip: its
// convex relaxation pushes a sliding contact apart in proportion to μ |v_t|,
// and at wiping speeds the tip bounced off the board (0 ↔ 40 N at ms scale;
// docs/control.md "Friction"). MuJoCo keeps the normal (frictionless, condim
// 1) contact; this force is applied at the contact point each substep.
#include <Eigen/Core>

namespace tandem::sim {

struct BristleParams {
  double mu = 0.0;              ///< Coulomb coefficient
  double stiffness_N_m = 1e4;   ///< tangential stiffness while sticking (eraser pad)
  double damping_Ns_m = 100.0;  ///< damping of the bristle while sticking
};

class TipFriction {
 public:
  explicit TipFriction(const BristleParams& p) : p_(p) {}

  /// One substep of length dt_s: f_n ≥ 0 the normal force of the contact,
  /// `normal` its unit normal, `v` the tip's velocity at the contact point
  /// (world). Returns the friction force on the tip (world, in the tangent
  /// plane, |f| ≤ μ f_n). Without contact (f_n ≤ 0) the bristle relaxes.
  Eigen::Vector3d update(double f_n, const Eigen::Vector3d& normal, const Eigen::Vector3d& v, double dt_s);

  [[nodiscard]] bool sliding() const noexcept { return sliding_; }
  void reset() noexcept {
    z_.setZero();
    sliding_ = false;
  }

 private:
  BristleParams p_;
  Eigen::Vector3d z_ = Eigen::Vector3d::Zero();  ///< bristle deflection, m (tangent plane)
  bool sliding_ = false;
};

}  // namespace tandem::sim
