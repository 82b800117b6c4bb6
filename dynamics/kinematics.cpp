#include "dynamics/kinematics.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "dynamics/detail/passes.hpp"
#include "dynamics/detail/sin_cos.hpp"

namespace tandem::dynamics {
namespace detail {

namespace {

/// λ_T_i(q_i) = X_T · X_J(q_i). Forced inline: with two callers GCC kept it
/// out of line, a call per joint inside the hot kinematics loops.
[[gnu::always_inline]] inline void joint_transform(const Model& model, int i, double qi,
                                                   Transform& T) noexcept {
  const auto k = static_cast<std::size_t>(i);
  const Transform& X_T = model.T_parent_joint[k];
  if (model.type[k] == JointType::kRevolute && model.axis_is_z[k]) {
    // X_T.R * Rz(q) column by column (most URDF joints turn about z).
    double s = 0.0, c = 1.0;
    sin_cos(qi, s, c);
    T.R.col(0) = c * X_T.R.col(0) + s * X_T.R.col(1);
    T.R.col(1) = c * X_T.R.col(1) - s * X_T.R.col(0);
    T.R.col(2) = X_T.R.col(2);
    T.p = X_T.p;
  } else if (model.type[k] == JointType::kRevolute) {
    T.R = X_T.R * Eigen::AngleAxisd(qi, model.axis[k]).toRotationMatrix();
    T.p = X_T.p;
  } else {
    T.R = X_T.R;
    T.p = X_T.p + X_T.R * (qi * model.axis[k]);
  }
}

}  // namespace

void joint_transforms_pass(const Model& model, Workspace& ws, VecXRef q) noexcept {
  for (int i = 0; i < model.n; ++i)
    joint_transform(model, i, q[i], ws.T_parent_body[static_cast<std::size_t>(i)]);
}

void world_poses_pass(const Model& model, Workspace& ws) noexcept {
  for (int i = 0; i < model.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int par = model.parent[k];
    ws.T_world_body[k] =
        par < 0 ? ws.T_parent_body[k] : ws.T_world_body[static_cast<std::size_t>(par)] * ws.T_parent_body[k];
  }
}

void kinematics_pass(const Model& model, Workspace& ws, VecXRef q) noexcept {
  // One loop: each world pose is formed while its joint transform is still in registers.
  for (int i = 0; i < model.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Transform& T = ws.T_parent_body[k];
    joint_transform(model, i, q[i], T);
    const int par = model.parent[k];
    ws.T_world_body[k] = par < 0 ? T : ws.T_world_body[static_cast<std::size_t>(par)] * T;
  }
}

}  // namespace detail

Status forward_kinematics(const Model& model, Workspace& ws, VecXRef q) noexcept {
  if (const Status s = detail::check(model, q); s != Status::kOk) return s;
  detail::kinematics_pass(model, ws, q);
  return Status::kOk;
}

Transform frame_pose(const Workspace& ws, const OpFrame& frame) noexcept {
  if (frame.body < 0) return frame.T_body_frame;
  return ws.T_world_body[static_cast<std::size_t>(frame.body)] * frame.T_body_frame;
}

}  // namespace tandem::dynamics
