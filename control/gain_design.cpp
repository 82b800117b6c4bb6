#include "control/gain_design.hpp"

namespace tandem::control {

PdGains design_pd(double omega_n_rad_s, double zeta) noexcept {
  return PdGains{omega_n_rad_s * omega_n_rad_s, 2.0 * zeta * omega_n_rad_s};
}

}  // namespace tandem::control
