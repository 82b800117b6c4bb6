#include "dynamics/crba.hpp"

#include "dynamics/detail/passes.hpp"

namespace tandem::dynamics {
namespace detail {

void crba_pass(const Model& model, Workspace& ws) noexcept {
  // THEORY.md 2.3 with every quantity in W (as Pinocchio does): the composite
  // inertias then add without transforms, and A_ij = S_jᵀ Ic_i S_i is a 6-dot
  // per entry instead of carrying F = Ic_i S_i through each joint transform
  // up the chain.
  const int n = model.n;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ws.Ic[k] = model.inertia[k].is_zero() ? Inertia{} : model.inertia[k].to_parent(ws.T_world_body[k]);
    ws.S_world[k] = world_motion_subspace(model, ws, i);
  }
  for (int i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const int par = model.parent[k];
    if (par >= 0) ws.Ic[static_cast<std::size_t>(par)] += ws.Ic[k];
  }
  for (int i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec6 F = ws.Ic[k] * ws.S_world[k];
    ws.A(i, i) = ws.S_world[k].dot(F) + model.armature[k];
    for (int j = model.parent[k]; j >= 0; j = model.parent[static_cast<std::size_t>(j)]) {
      ws.A(i, j) = ws.S_world[static_cast<std::size_t>(j)].dot(F);
      ws.A(j, i) = ws.A(i, j);
    }
  }
  // Entries of joints on different branches stay zero.
}

}  // namespace detail

Status crba(const Model& model, Workspace& ws, VecXRef q) noexcept {
  if (const Status s = detail::check(model, q); s != Status::kOk) return s;
  detail::kinematics_pass(model, ws, q);
  ws.A.setZero(model.n, model.n);
  detail::crba_pass(model, ws);
  return Status::kOk;
}

}  // namespace tandem::dynamics
