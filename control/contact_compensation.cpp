#include "control/contact_compensation.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::control {
namespace {

// Scales `v` down to norm ≤ limit.
void clamp_norm(Eigen::Ref<Vec3> v, double limit) noexcept {
  const double n = v.norm();
  if (n > limit) v *= limit / n;
}

}  // namespace

const Vec6& ForceIntegral::update(const Vec6& f_desired, const Vec6& f_sensed, const Mat6& Omega_bar,
                                  double ki_1_s, double dt_s) noexcept {
  if (ki_1_s <= 0.0) {
    integral_.setZero();
    return integral_;
  }
  const Vec6 fd = Omega_bar * f_desired;
  const Vec6 fs = Omega_bar * f_sensed;
  const bool in_contact = fs.tail<3>().dot(fd.tail<3>()) > 0.2 * fd.tail<3>().squaredNorm() ||
                          fs.head<3>().dot(fd.head<3>()) > 0.2 * fd.head<3>().squaredNorm();
  if (in_contact) {
    integral_.noalias() += (ki_1_s * dt_s) * (fd - fs);
  } else {
    // Out of contact (lifted off, or not yet landed) the integral fades
    // (time constant 0.1 s), so a new contact does not start with a stale push.
    integral_ *= std::max(0.0, 1.0 - dt_s / kReleaseTime_s);
  }
  clamp_norm(integral_.head<3>(), 0.5 * fd.head<3>().norm());
  clamp_norm(integral_.tail<3>(), 0.5 * fd.tail<3>().norm());
  return integral_;
}

const Vec6& FrictionFeedForward::update(const Vec6& f_desired, const Vec6& f_sensed, const Vec6& xdot,
                                        const Vec6& xdot_desired, const Mat6& Omega, double fraction,
                                        double dt_s) noexcept {
  const Mat3 Om = Omega.bottomRightCorner<3, 3>();
  const Mat3 Ob = Mat3::Identity() - Om;
  const double f_n_desired = (Ob * f_desired.tail<3>()).norm();
  const double f_n = (Ob * f_sensed.tail<3>()).norm();
  const Vec3 v_t = Om * xdot.tail<3>();
  const bool in_contact = f_n_desired > 0.0 && f_n > 0.2 * f_n_desired;
  // μ is observable only while the tip slides in contact.
  if (in_contact && v_t.norm() > kSlideSpeed_m_s) {
    const double mu_measured = std::min((Om * f_sensed.tail<3>()).norm() / f_n, kMuMax);
    mu_hat_ += (1.0 - std::exp(-dt_s / kTimeConstant_s)) * (mu_measured - mu_hat_);
  }
  force_.setZero();
  // No friction without contact: a lifted tool must not be pushed sideways.
  if (fraction <= 0.0 || !in_contact) return force_;
  // Along the desired sliding direction, smoothly to zero at a reversal.
  const Vec3 v_d = Om * xdot_desired.tail<3>();
  const double s = std::sqrt(v_d.squaredNorm() + kSlideSpeed_m_s * kSlideSpeed_m_s);
  force_.tail<3>() = (fraction * mu_hat_ * f_n_desired / s) * v_d;
  return force_;
}

}  // namespace tandem::control
