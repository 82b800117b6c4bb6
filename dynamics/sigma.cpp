#include "dynamics/sigma.hpp"

#include <limits>

namespace tandem::dynamics {

double sigma_w(const MatT& M_scaled, const VecT& w) noexcept {
  const double n2 = w.squaredNorm();
  const double inv = w.dot(M_scaled * w) / n2;
  return inv > 0.0 ? 1.0 / inv : std::numeric_limits<double>::infinity();
}

}  // namespace tandem::dynamics
