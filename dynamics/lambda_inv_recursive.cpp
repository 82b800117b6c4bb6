#include "dynamics/lambda_inv_recursive.hpp"

#include "dynamics/detail/passes.hpp"

namespace tandem::dynamics {

Status lambda_inv_recursive(const Model& model, Workspace& ws, const OpFrame& frame, VecXRef q) noexcept {
  if (const Status s = detail::check(model, q); s != Status::kOk) return s;
  if (frame.body < 0) return Status::kNoBody;
  detail::kinematics_pass(model, ws, q);
  const int n = model.n;
  // Backward pass: articulated inertias (ABA pass 2 without bias terms).
  for (int i = 0; i < n; ++i)
    ws.IA[static_cast<std::size_t>(i)] = model.inertia[static_cast<std::size_t>(i)].matrix();
  for (int i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec6 S = detail::motion_subspace(model, i);
    ws.U[k] = ws.IA[k] * S;
    ws.D_inv[k] = 1.0 / (S.dot(ws.U[k]) + model.armature[k]);
    const int par = model.parent[k];
    if (par >= 0) {
      const Mat6 Ia = ws.IA[k] - ws.D_inv[k] * ws.U[k] * ws.U[k].transpose();
      const Mat6 X = ws.T_parent_body[k].motion_matrix_to_child();
      ws.IA[static_cast<std::size_t>(par)].noalias() += X.transpose() * Ia * X;
    }
  }
  // Path root..k (only these bodies see the test wrench).
  std::array<int, kMaxDof> path{};
  int len = 0;
  for (int i = frame.body; i >= 0; i = model.parent[static_cast<std::size_t>(i)])
    path[static_cast<std::size_t>(len++)] = i;
  // Force transmissibility: Φ_k = I; Φ_λ = Xᵀ (I − U D⁻¹ Sᵀ) Φ_i.
  ws.Phi[static_cast<std::size_t>(frame.body)].setIdentity();
  for (int t = 0; t + 1 < len; ++t) {
    const int i = path[static_cast<std::size_t>(t)];
    const auto k = static_cast<std::size_t>(i);
    const Vec6 S = detail::motion_subspace(model, i);
    const Mat6 X = ws.T_parent_body[k].motion_matrix_to_child();
    const Mat6 P = Mat6::Identity() - ws.D_inv[k] * ws.U[k] * S.transpose();
    ws.Phi[static_cast<std::size_t>(path[static_cast<std::size_t>(t + 1)])].noalias() =
        X.transpose() * (P * ws.Phi[k]);
  }
  // Forward pass: Ψ_i = (I − S D⁻¹ Uᵀ) X Ψ_λ + S D⁻¹ Sᵀ Φ_i.
  for (int t = len - 1; t >= 0; --t) {
    const int i = path[static_cast<std::size_t>(t)];
    const auto k = static_cast<std::size_t>(i);
    const Vec6 S = detail::motion_subspace(model, i);
    const Vec6 SD = ws.D_inv[k] * S;
    ws.Psi[k].noalias() = SD * (S.transpose() * ws.Phi[k]);
    if (t + 1 < len) {
      const Mat6 X = ws.T_parent_body[k].motion_matrix_to_child();
      const Mat6 XPsi = X * ws.Psi[static_cast<std::size_t>(path[static_cast<std::size_t>(t + 1)])];
      ws.Psi[k].noalias() += XPsi - SD * (ws.U[k].transpose() * XPsi);
    }
  }
  // To the frame at P with world orientation: Λ⁻¹ = X Ψ_k Xᵀ.
  const auto kb = static_cast<std::size_t>(frame.body);
  Transform T_body_P;
  T_body_P.R = ws.T_world_body[kb].R.transpose();
  T_body_P.p = frame.T_body_frame.p;
  const Mat6 XP = T_body_P.motion_matrix_to_child();
  ws.Lambda_inv_recursive.noalias() = XP * ws.Psi[kb] * XP.transpose();
  return Status::kOk;
}

}  // namespace tandem::dynamics
