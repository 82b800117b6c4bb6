#include "dynamics/jacobian.hpp"

#include "dynamics/detail/passes.hpp"
#include "dynamics/kinematics.hpp"

namespace tandem::dynamics {
namespace detail {

void jacobian_pass(const Model& model, Workspace& ws, const OpFrame& frame) noexcept {
  ws.T_world_frame = frame_pose(ws, frame);
  const Vec3& p = ws.T_world_frame.p;
  const std::uint32_t path = frame.body >= 0 ? model.support[static_cast<std::size_t>(frame.body)] : 0u;
  for (int j = 0; j < model.n; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if ((path & (1u << k)) == 0u) {
      ws.J.col(j).setZero();
      continue;
    }
    const Transform& T = ws.T_world_body[k];
    const Vec3 z = T.R * model.axis[k];
    if (model.type[k] == JointType::kRevolute) {
      ws.J.col(j).head<3>() = z;
      ws.J.col(j).tail<3>() = z.cross(p - T.p);
    } else {
      ws.J.col(j).head<3>().setZero();
      ws.J.col(j).tail<3>() = z;
    }
  }
}

void jdot_qdot_pass(const Model& /*model*/, Workspace& ws, const OpFrame& frame) noexcept {
  if (frame.body < 0) {
    ws.Jdot_qdot.setZero();
    return;
  }
  const auto k = static_cast<std::size_t>(frame.body);
  const Transform& T = ws.T_world_body[k];
  const Vec3 r = frame.T_body_frame.p;  // P in body coordinates
  const Vec6& v = ws.v[k];
  const Vec6& a = ws.a[k];
  const Vec3 omega = T.R * v.head<3>();
  const Vec3 v_P = T.R * (v.tail<3>() + v.head<3>().cross(r));
  ws.Jdot_qdot.head<3>() = T.R * a.head<3>();
  ws.Jdot_qdot.tail<3>() = T.R * (a.tail<3>() + a.head<3>().cross(r)) + omega.cross(v_P);
}

}  // namespace detail

Status frame_jacobian(const Model& model, Workspace& ws, const OpFrame& frame, VecXRef q) noexcept {
  if (const Status s = detail::check(model, q); s != Status::kOk) return s;
  detail::kinematics_pass(model, ws, q);
  detail::jacobian_pass(model, ws, frame);
  return frame.body < 0 ? Status::kNoBody : Status::kOk;
}

Status frame_jdot_qdot(const Model& model, Workspace& ws, const OpFrame& frame, VecXRef q,
                       VecXRef qd) noexcept {
  for (const VecXRef* x : {&q, &qd}) {
    if (const Status s = detail::check(model, *x); s != Status::kOk) return s;
  }
  detail::kinematics_pass(model, ws, q);
  detail::rnea_pass(model, ws, qd.data(), nullptr, false, ws.b);
  detail::jdot_qdot_pass(model, ws, frame);
  return frame.body < 0 ? Status::kNoBody : Status::kOk;
}

}  // namespace tandem::dynamics
