#include "dynamics/crba.hpp"

#include "dynamics/detail/passes.hpp"

namespace tandem::dynamics {
namespace detail {

void crba_pass(const Model& model, Workspace& ws) noexcept {
  const int n = model.n;
  for (int i = 0; i < n; ++i) ws.Ic[static_cast<std::size_t>(i)] = model.inertia[static_cast<std::size_t>(i)];
  for (int i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const int par = model.parent[k];
    if (par >= 0) ws.Ic[static_cast<std::size_t>(par)] += ws.Ic[k].to_parent(ws.T_parent_body[k]);
    Vec6 F = ws.Ic[k] * motion_subspace(model, i);
    ws.A(i, i) = motion_subspace(model, i).dot(F) + model.armature[k];
    int j = i;
    while (model.parent[static_cast<std::size_t>(j)] >= 0) {
      F = ws.T_parent_body[static_cast<std::size_t>(j)].force_to_parent(F);
      j = model.parent[static_cast<std::size_t>(j)];
      ws.A(i, j) = F.dot(motion_subspace(model, j));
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
