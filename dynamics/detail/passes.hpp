#pragma once
// Internal building blocks shared by the public algorithms; they assume the
// inputs were checked and (except the kinematics passes) that ws.T_parent_body
// holds the joint transforms of the current q, and ws.T_world_body the world
// poses where a pass needs them (Jacobian, J̇q̇). Not a public API.
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics::detail {

/// kOk, kBadSize or kNotFinite. Inline: it runs on every input of every
/// algorithm, and out of line its call cost more than the loop (perf).
[[nodiscard]] inline Status check(const Model& model, VecXRef x) noexcept {
  if (x.size() != model.n) return Status::kBadSize;
  double sum = 0.0;  // finite iff every entry is: NaN and ±inf propagate through x − x
  for (Eigen::Index i = 0; i < x.size(); ++i) sum += x[i] - x[i];
  return sum == 0.0 ? Status::kOk : Status::kNotFinite;
}
/// ws.T_parent_body only: RNEA needs no world poses.
void joint_transforms_pass(const Model& model, Workspace& ws, VecXRef q) noexcept;
/// ws.T_world_body from ws.T_parent_body.
void world_poses_pass(const Model& model, Workspace& ws) noexcept;
/// Both of the above.
void kinematics_pass(const Model& model, Workspace& ws, VecXRef q) noexcept;
/// RNEA with q̇ = qd (nullptr: 0), q̈ = qdd (nullptr: 0); writes out; leaves ws.v, ws.a.
void rnea_pass(const Model& model, Workspace& ws, const double* qd, const double* qdd, bool gravity,
               VecX& out) noexcept;
/// Needs ws.T_world_body; leaves the composite inertias (W) in ws.Ic and ws.S_world.
void crba_pass(const Model& model, Workspace& ws) noexcept;
/// g(q) from the composite inertias and S_world of a crba_pass: O(n), no second RNEA.
void gravity_from_composites(const Model& model, const Workspace& ws, VecX& out) noexcept;
void jacobian_pass(const Model& model, Workspace& ws, const OpFrame& frame) noexcept;
/// Uses ws.v, ws.a of a rnea_pass with q̈ = 0 and gravity off.
void jdot_qdot_pass(const Model& model, Workspace& ws, const OpFrame& frame) noexcept;

/// Motion subspace S_i (joint axis, angular first) in body coordinates.
[[nodiscard]] inline Vec6 motion_subspace(const Model& model, int i) noexcept {
  Vec6 S = Vec6::Zero();
  const auto k = static_cast<std::size_t>(i);
  if (model.type[k] == JointType::kRevolute) {
    S.head<3>() = model.axis[k];
  } else {
    S.tail<3>() = model.axis[k];
  }
  return S;
}

/// S_i in W at the world origin: [z; o × z] (revolute, axis z through o) or
/// [0; z] (prismatic), from ws.T_world_body.
[[nodiscard, gnu::always_inline]] inline Vec6 world_motion_subspace(const Model& model, const Workspace& ws,
                                                                    int i) noexcept {
  const auto k = static_cast<std::size_t>(i);
  const Transform& T = ws.T_world_body[k];
  const Vec3 z = T.R * model.axis[k];
  Vec6 S;
  if (model.type[k] == JointType::kRevolute) {
    S << z, T.p.cross(z);
  } else {
    S << Vec3::Zero(), z;
  }
  return S;
}

}  // namespace tandem::dynamics::detail
