#include "dynamics/rnea.hpp"

#include "dynamics/detail/passes.hpp"

namespace tandem::dynamics {
namespace detail {

void rnea_pass(const Model& model, Workspace& ws, const double* qd, const double* qdd, bool gravity,
               VecX& out) noexcept {
  // Gravity as a fictitious base acceleration a_0 = [0; -g0] (THEORY.md 2.2).
  Vec6 a0 = Vec6::Zero();
  if (gravity) a0[5] = kGravity_m_s2;
  for (int i = 0; i < model.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Transform& T = ws.T_parent_body[k];
    const int par = model.parent[k];
    const Vec6 S = motion_subspace(model, i);
    const double qdi = qd != nullptr ? qd[i] : 0.0;
    const double qddi = qdd != nullptr ? qdd[i] : 0.0;
    if (par < 0) {
      ws.v[k] = S * qdi;
      ws.a[k] = T.motion_to_child(a0) + S * qddi;
    } else {
      const auto pk = static_cast<std::size_t>(par);
      ws.v[k] = T.motion_to_child(ws.v[pk]) + S * qdi;
      ws.a[k] = T.motion_to_child(ws.a[pk]) + S * qddi + cross_motion(ws.v[k], S * qdi);
    }
    const Inertia& I = model.inertia[k];
    ws.f[k] = I * ws.a[k] + cross_force(ws.v[k], I * ws.v[k]);
  }
  for (int i = model.n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const double qddi = qdd != nullptr ? qdd[i] : 0.0;
    out[i] = motion_subspace(model, i).dot(ws.f[k]) + model.armature[k] * qddi;
    const int par = model.parent[k];
    if (par >= 0) ws.f[static_cast<std::size_t>(par)] += ws.T_parent_body[k].force_to_parent(ws.f[k]);
  }
}

}  // namespace detail

Status rnea(const Model& model, Workspace& ws, VecXRef q, VecXRef qd, VecXRef qdd, Gravity gravity) noexcept {
  for (const VecXRef* x : {&q, &qd, &qdd}) {
    if (const Status s = detail::check(model, *x); s != Status::kOk) return s;
  }
  detail::kinematics_pass(model, ws, q);
  detail::rnea_pass(model, ws, qd.data(), qdd.data(), gravity == Gravity::kOn, ws.tau);
  return Status::kOk;
}

Status bias_and_gravity(const Model& model, Workspace& ws, VecXRef q, VecXRef qd) noexcept {
  for (const VecXRef* x : {&q, &qd}) {
    if (const Status s = detail::check(model, *x); s != Status::kOk) return s;
  }
  detail::kinematics_pass(model, ws, q);
  detail::rnea_pass(model, ws, nullptr, nullptr, true, ws.g);
  detail::rnea_pass(model, ws, qd.data(), nullptr, false, ws.b);
  ws.bg = ws.b + ws.g;
  return Status::kOk;
}

Status gravity_forces(const Model& model, Workspace& ws, VecXRef q) noexcept {
  if (const Status s = detail::check(model, q); s != Status::kOk) return s;
  detail::kinematics_pass(model, ws, q);
  detail::rnea_pass(model, ws, nullptr, nullptr, true, ws.g);
  return Status::kOk;
}

}  // namespace tandem::dynamics
