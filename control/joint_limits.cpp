#include "control/joint_limits.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/spatial/types.hpp"

namespace tandem::control {

LimitReport apply_joint_limits(const JointLimits& limits, const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd,
                               const Eigen::Ref<const Eigen::VectorXd>& A_diag,
                               Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  LimitReport r;
  static_assert(dynamics::kMaxDof <= 32, "LimitReport masks hold one bit per joint");
  const auto n = std::min<Eigen::Index>(tau.size(), dynamics::kMaxDof);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto bit = std::uint32_t{1} << static_cast<unsigned>(j);
    const double lo = limits.q_min(j), hi = limits.q_max(j);
    if (q(j) < lo || q(j) > hi) r.position_violation |= bit;
    if (std::abs(qd(j)) > limits.qd_max(j)) r.velocity_violation |= bit;
    // Penetration into the soft margin (positive inside it), finite limits only.
    double push = 0.0;
    if (std::isfinite(lo) && q(j) < lo + limits.soft_margin) {
      const double d = lo + limits.soft_margin - q(j);
      push = limits.soft_stiffness * d - limits.soft_damping * std::min(qd(j), 0.0);
    } else if (std::isfinite(hi) && q(j) > hi - limits.soft_margin) {
      const double d = q(j) - (hi - limits.soft_margin);
      push = -limits.soft_stiffness * d - limits.soft_damping * std::max(qd(j), 0.0);
    }
    if (push != 0.0) {
      tau(j) += A_diag(j) * push;
      r.in_soft_zone |= bit;
    }
    const double t_max = limits.tau_max(j);
    if (tau(j) > t_max || tau(j) < -t_max) {
      tau(j) = std::clamp(tau(j), -t_max, t_max);
      r.torque_clamped |= bit;
    }
  }
  return r;
}

}  // namespace tandem::control
