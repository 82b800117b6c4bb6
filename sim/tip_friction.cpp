#include "sim/tip_friction.hpp"

namespace tandem::sim {

Eigen::Vector3d TipFriction::update(double f_n, const Eigen::Vector3d& normal, const Eigen::Vector3d& v,
                                    double dt_s) {
  if (f_n <= 0.0 || p_.mu <= 0.0) {
    reset();
    return Eigen::Vector3d::Zero();
  }
  const Eigen::Vector3d v_t = v - normal * normal.dot(v);
  // The surface may turn under a moving contact: keep the deflection in
  // the current tangent plane.
  z_ -= normal * normal.dot(z_);
  z_ += v_t * dt_s;
  const double f_max = p_.mu * f_n;
  const double f_spring = p_.stiffness_N_m * z_.norm();
  sliding_ = f_spring > f_max;
  if (sliding_) {
    // At the cone's edge: the slider moves, the spring stays at μ f_n.
    z_ *= f_max / f_spring;
    return -p_.stiffness_N_m * z_;
  }
  Eigen::Vector3d f = -p_.stiffness_N_m * z_ - p_.damping_Ns_m * v_t;
  const double n = f.norm();
  if (n > f_max) f *= f_max / n;
  return f;
}

}  // namespace tandem::sim
