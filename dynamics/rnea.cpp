#include "dynamics/rnea.hpp"

#include "dynamics/detail/passes.hpp"

namespace tandem::dynamics {
namespace detail {

void rnea_pass(const Model& model, Workspace& ws, const double* qd, const double* qdd, bool gravity,
               VecX& out) noexcept {
  // Angular and linear halves as separate 3-vectors, and S q̇ added to the one
  // half it touches: the generic 6-vector forms multiply by S's zeros.
  // Gravity as a fictitious base acceleration a_0 = [0; -g0] (THEORY.md 2.2).
  const Vec3 a0_lin(0.0, 0.0, gravity ? kGravity_m_s2 : 0.0);
  for (int i = 0; i < model.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Transform& T = ws.T_parent_body[k];
    const auto Rt = T.R.transpose();
    const int par = model.parent[k];
    const Vec3& u = model.axis[k];
    const double qdi = qd != nullptr ? qd[i] : 0.0;
    const double qddi = qdd != nullptr ? qdd[i] : 0.0;
    Vec3 w, v, dw, dv;  // body velocity [w; v] and acceleration [dw; dv], body coordinates
    if (par < 0) {
      w.setZero();
      v.setZero();
      dw.setZero();
      dv.noalias() = Rt * a0_lin;
    } else {
      const auto pk = static_cast<std::size_t>(par);
      const Vec3 wp = ws.v[pk].head<3>(), vp = ws.v[pk].tail<3>();
      const Vec3 dwp = ws.a[pk].head<3>(), dvp = ws.a[pk].tail<3>();
      w.noalias() = Rt * wp;
      v.noalias() = Rt * (vp - T.p.cross(wp));
      dw.noalias() = Rt * dwp;
      dv.noalias() = Rt * (dvp - T.p.cross(dwp));
    }
    // v_i = X v_λ + S q̇; a_i = X a_λ + S q̈ + v_i × S q̇ (u × u = 0 drops a term).
    const Vec3 uqd = qdi * u;
    if (model.type[k] == JointType::kRevolute && model.axis_is_z[k]) {
      // The same with u = e_z written out (most URDF joints): the cross
      // products with q̇ e_z have two non-zero terms each.
      dw += Vec3(w.y() * qdi, -w.x() * qdi, qddi);
      dv += Vec3(v.y() * qdi, -v.x() * qdi, 0.0);
      w.z() += qdi;
    } else if (model.type[k] == JointType::kRevolute) {
      dw += qddi * u + w.cross(uqd);
      dv += v.cross(uqd);
      w += uqd;
    } else {
      dv += qddi * u + w.cross(uqd);
      v += uqd;
    }
    ws.v[k] << w, v;
    ws.a[k] << dw, dv;
    // f = I a + v ×* (I v).
    const Inertia& I = model.inertia[k];
    if (I.is_zero()) {
      ws.f[k].setZero();
      continue;
    }
    const Vec3 nv = I.Ibar * w + I.h.cross(v), fv = I.m * v - I.h.cross(w);
    const Vec3 na = I.Ibar * dw + I.h.cross(dv), fa = I.m * dv - I.h.cross(dw);
    ws.f[k] << na + w.cross(nv) + v.cross(fv), fa + w.cross(fv);
  }
  for (int i = model.n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const double qddi = qdd != nullptr ? qdd[i] : 0.0;
    const Vec3 n = ws.f[k].head<3>(), f = ws.f[k].tail<3>();
    const double s_f = model.type[k] == JointType::kRevolute ? model.axis[k].dot(n) : model.axis[k].dot(f);
    out[i] = s_f + model.armature[k] * qddi;
    const int par = model.parent[k];
    if (par >= 0) {
      const Transform& T = ws.T_parent_body[k];
      const Vec3 Rf = T.R * f;
      ws.f[static_cast<std::size_t>(par)].head<3>() += T.R * n + T.p.cross(Rf);
      ws.f[static_cast<std::size_t>(par)].tail<3>() += Rf;
    }
  }
}

void gravity_from_composites(const Model& model, const Workspace& ws, VecX& out) noexcept {
  // With q̇ = q̈ = 0 every body below joint i has the acceleration a_0 = [0; -g0],
  // so g_i = S_iᵀ Ic_i a_0 with Ic_i a_0 = [h × (-g0); m (-g0)] (all in W).
  const Vec3 a0(0.0, 0.0, kGravity_m_s2);
  for (int i = 0; i < model.n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Inertia& Ic = ws.Ic[k];
    const Vec6& S = ws.S_world[k];
    out[i] = S.head<3>().dot(Ic.h.cross(a0)) + Ic.m * S.tail<3>().dot(a0);
  }
}

}  // namespace detail

Status rnea(const Model& model, Workspace& ws, VecXRef q, VecXRef qd, VecXRef qdd, Gravity gravity) noexcept {
  for (const VecXRef* x : {&q, &qd, &qdd}) {
    if (const Status s = detail::check(model, *x); s != Status::kOk) return s;
  }
  detail::joint_transforms_pass(model, ws, q);
  detail::rnea_pass(model, ws, qd.data(), qdd.data(), gravity == Gravity::kOn, ws.tau);
  return Status::kOk;
}

Status bias_and_gravity(const Model& model, Workspace& ws, VecXRef q, VecXRef qd) noexcept {
  for (const VecXRef* x : {&q, &qd}) {
    if (const Status s = detail::check(model, *x); s != Status::kOk) return s;
  }
  detail::joint_transforms_pass(model, ws, q);
  detail::rnea_pass(model, ws, nullptr, nullptr, true, ws.g);
  detail::rnea_pass(model, ws, qd.data(), nullptr, false, ws.b);
  ws.bg = ws.b + ws.g;
  return Status::kOk;
}

Status gravity_forces(const Model& model, Workspace& ws, VecXRef q) noexcept {
  if (const Status s = detail::check(model, q); s != Status::kOk) return s;
  detail::joint_transforms_pass(model, ws, q);
  detail::rnea_pass(model, ws, nullptr, nullptr, true, ws.g);
  return Status::kOk;
}

}  // namespace tandem::dynamics
