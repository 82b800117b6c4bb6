#include "control/min_jerk.hpp"

#include <cmath>

namespace tandem::control {

Scaling min_jerk(double t_s, double duration_s) noexcept {
  if (t_s <= 0.0) return {0.0, 0.0, 0.0};
  if (t_s >= duration_s) return {1.0, 0.0, 0.0};
  const double tau = t_s / duration_s;
  const double tau2 = tau * tau;
  const double tau3 = tau2 * tau;
  Scaling out;
  out.s = tau3 * (10.0 - 15.0 * tau + 6.0 * tau2);
  out.ds_1_s = 30.0 * tau2 * (1.0 - 2.0 * tau + tau2) / duration_s;
  out.dds_1_s2 = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2) / (duration_s * duration_s);
  return out;
}

double min_jerk_peak_accel(double duration_s) noexcept {
  return 10.0 / (std::sqrt(3.0) * duration_s * duration_s);
}

}  // namespace tandem::control
