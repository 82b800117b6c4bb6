#pragma once
// Internal building blocks shared by the public algorithms; they assume the
// inputs were checked and (except kinematics_pass) that ws.T_parent_body and
// ws.T_world_body hold the kinematics of the current q. Not a public API.
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics::detail {

/// kOk, kBadSize or kNotFinite.
[[nodiscard]] Status check(const Model& model, VecXRef x) noexcept;
void kinematics_pass(const Model& model, Workspace& ws, VecXRef q) noexcept;
/// RNEA with q̇ = qd (nullptr: 0), q̈ = qdd (nullptr: 0); writes out; leaves ws.v, ws.a.
void rnea_pass(const Model& model, Workspace& ws, const double* qd, const double* qdd, bool gravity,
               VecX& out) noexcept;
void crba_pass(const Model& model, Workspace& ws) noexcept;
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

}  // namespace tandem::dynamics::detail
