#include "cooperation/object_estimate.hpp"

#include <Eigen/Geometry>
#include <cassert>

#include "cooperation/grasp_transfer.hpp"

namespace tandem::cooperation {

ObjectEstimate object_from_grasp(const GraspFrame& g, const Mat3& R_W_G, const Vec3& p_W_G_m,
                                 const Vec6& twist_G) noexcept {
  ObjectEstimate o;
  o.R_W_O = R_W_G * g.R_O_G.transpose();
  o.r_m = o.R_W_O * g.r_O_m;
  o.p_W_O_m = p_W_G_m - o.r_m;
  o.twist_O = twist_to_object(o.r_m, twist_G);
  return o;
}

void grasp_from_object(const GraspFrame& g, const ObjectEstimate& object, Mat3& R_W_G,
                       Vec3& p_W_G_m) noexcept {
  R_W_G = object.R_W_O * g.R_O_G;
  p_W_G_m = object.p_W_O_m + object.R_W_O * g.r_O_m;
}

ObjectEstimate mean_estimate(std::span<const ObjectEstimate> estimates) noexcept {
  assert(!estimates.empty());
  ObjectEstimate m;
  m.p_W_O_m.setZero();
  m.twist_O.setZero();
  const Eigen::Quaterniond q0(estimates.front().R_W_O);
  Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
  for (const ObjectEstimate& e : estimates) {
    m.p_W_O_m += e.p_W_O_m;
    m.twist_O += e.twist_O;
    Eigen::Quaterniond q(e.R_W_O);
    // q and −q are one rotation: add them all on q0's side.
    if (q.dot(q0) < 0.0) q.coeffs() = -q.coeffs();
    q_sum += q.coeffs();
  }
  const double n = static_cast<double>(estimates.size());
  m.p_W_O_m /= n;
  m.twist_O /= n;
  Eigen::Quaterniond q_mean;
  q_mean.coeffs() = q_sum.normalized();
  m.R_W_O = q_mean.toRotationMatrix();
  m.r_m.setZero();
  return m;
}

}  // namespace tandem::cooperation
