#include "dynamics/op_space.hpp"

#include "dynamics/detail/fixed_n.hpp"
#include "dynamics/detail/passes.hpp"
#include "dynamics/detail/task_fixed_decl.hpp"

namespace tandem::dynamics {

// The build instantiates every n up to TANDEM_FIXED_DOF_MAX
// (op_space_fixed_*.cpp, one file per joint count; CMakeLists.txt).
#ifndef TANDEM_FIXED_DOF_MAX
#error "TANDEM_FIXED_DOF_MAX comes from dynamics/CMakeLists.txt"
#endif
constexpr int kFixedDofMax = TANDEM_FIXED_DOF_MAX;
static_assert(kFixedDofMax >= 8 && kFixedDofMax <= kMaxDof && kMaxDof == 16,
              "op_space_fixed_*.cpp exist for n up to 16: one file per added joint count");

namespace {

/// S = diag(ℓ I3, I3) for a 6-D task (angular rows first), I for 3-D.
void scale_rows(MatT& M, double l) noexcept {
  if (M.rows() != 6) return;
  M.topRows<3>() *= l;
  M.leftCols<3>() *= l;
}

/// M = S Λ⁻¹ S and its eigen-decomposition; m_min.
void scaled_spectrum(TaskSpace& t, double l) noexcept {
  t.M_scaled = t.Lambda_inv;
  scale_rows(t.M_scaled, l);
  if (t.m == 6) {
    t.eig6.compute(Mat6(t.M_scaled));
    t.U = t.eig6.eigenvectors();
    t.m_k = t.eig6.eigenvalues();
  } else {
    t.eig3.compute(Eigen::Matrix3d(t.M_scaled));  // iterative QR (computeDirect is less accurate)
    t.U = t.eig3.eigenvectors();
    t.m_k = t.eig3.eigenvalues();
  }
  t.m_min = t.m_k[0];
}

}  // namespace

Status task_quantities(const Eigen::LLT<MatX>& llt, const VecX& b, const VecX& g, double length_scale_m,
                       double effective_mass_cap_kg, TaskSpace& out) noexcept {
  const double l = out.m == 6 ? length_scale_m : 1.0;
  // Y = L⁻¹ Jᵀ; Λ⁻¹ = Yᵀ Y (symmetric by construction, A⁻¹ never formed).
  out.Y = out.J.transpose();
  llt.matrixL().solveInPlace(out.Y);
  out.Lambda_inv.noalias() = out.Y.transpose() * out.Y;
  scaled_spectrum(out, l);
  // Λ = S U diag(h(m_k)) Uᵀ S with the absolute threshold ε = 1/M_max.
  const double eps = 1.0 / effective_mass_cap_kg;
  VecT h(out.m);
  out.damped = false;
  for (int k = 0; k < out.m; ++k) {
    const double mk = out.m_k[k];
    out.damped = out.damped || mk < eps;
    h[k] = damped_inverse(mk, eps);
  }
  const MatT& U = out.U;
  out.Lambda.noalias() = U * h.asDiagonal() * U.transpose();
  scale_rows(out.Lambda, l);
  // J̄ = L⁻ᵀ (Y Λ); μ = J̄ᵀ b − Λ J̇q̇; p = J̄ᵀ g.
  out.Jbar.noalias() = out.Y * out.Lambda;
  llt.matrixU().solveInPlace(out.Jbar);
  out.mu.noalias() = out.Jbar.transpose() * b;
  out.mu.noalias() -= out.Lambda * out.Jdot_qdot;
  out.p.noalias() = out.Jbar.transpose() * g;
  return Status::kOk;
}

void null_space_projector(TaskSpace& t) noexcept {
  t.N.setIdentity(t.Jbar.rows(), t.Jbar.rows());
  t.N.noalias() -= t.Jbar * t.J;
}

namespace {

/// A fixed-size instantiation for every joint count from the task dimension
/// to kFixedDofMax; the fixed-maximum-size path below the task dimension and
/// above kFixedDofMax.
Status dispatch_task_quantities(const Model& model, Workspace& ws) noexcept {
  TaskSpace& t = ws.task;
  const double l = model.length_scale_m, cap = model.effective_mass_cap_kg;
  const int n = model.n;
  Status s = Status::kOk;
  if (t.m == 6 && detail::with_fixed_n<6, kFixedDofMax>(n, [&](auto N) {
        s = detail::task_quantities_fixed<decltype(N)::value, 6>(ws.A, ws.b, ws.g, l, cap, t);
      }))
    return s;
  if (t.m == 3 && detail::with_fixed_n<3, kFixedDofMax>(n, [&](auto N) {
        s = detail::task_quantities_fixed<decltype(N)::value, 3>(ws.A, ws.b, ws.g, l, cap, t);
      }))
    return s;
  ws.llt.compute(ws.A);
  if (ws.llt.info() != Eigen::Success) return Status::kNotPositiveDefinite;
  return task_quantities(ws.llt, ws.b, ws.g, l, cap, t);
}

}  // namespace

Status operational_space(const Model& model, Workspace& ws, const OpFrame& frame, VecXRef q, VecXRef qd,
                         Task task) noexcept {
  for (const VecXRef* x : {&q, &qd}) {
    if (const Status s = detail::check(model, *x); s != Status::kOk) return s;
  }
  if (frame.body < 0) return Status::kNoBody;
  // One kinematics pass for everything; b with q̈ = 0, gravity off, whose
  // forward pass is exactly the J̇q̇ pass; g from CRBA's composite inertias.
  detail::kinematics_pass(model, ws, q);
  detail::rnea_pass(model, ws, qd.data(), nullptr, false, ws.b);
  detail::jdot_qdot_pass(model, ws, frame);
  detail::crba_pass(model, ws);
  detail::gravity_from_composites(model, ws, ws.g);
  ws.bg = ws.b + ws.g;
  detail::jacobian_pass(model, ws, frame);
  TaskSpace& t = ws.task;
  if (task == Task::kPose) {
    t.m = 6;
    t.J = ws.J;
    t.Jdot_qdot = ws.Jdot_qdot;
  } else {
    t.m = 3;
    t.J = ws.J.bottomRows<3>();
    t.Jdot_qdot = ws.Jdot_qdot.tail<3>();
  }
  return dispatch_task_quantities(model, ws);
}

Status arm_inverse_inertia(const Model& model, Workspace& ws, int first_arm_joint) noexcept {
  const int k = first_arm_joint;
  const int na = model.n - k;
  if (k < 0 || na <= 0) return Status::kBadSize;
  TaskSpace& t = ws.arm;
  t.m = ws.task.m;
  if (na == 6 && t.m == 6)
    return detail::arm_inverse_inertia_fixed<6, 6>(ws.A, ws.task.J, model.length_scale_m, t);
  if (na == 6 && t.m == 3) return detail::arm_inverse_inertia_fixed<6, 3>(ws.A, ws.task.J, 1.0, t);
  ws.A_arm = ws.A.bottomRightCorner(na, na);
  ws.llt_arm.compute(ws.A_arm);
  if (ws.llt_arm.info() != Eigen::Success) return Status::kNotPositiveDefinite;
  t.Y = ws.task.J.rightCols(na).transpose();
  ws.llt_arm.matrixL().solveInPlace(t.Y);
  t.Lambda_inv.noalias() = t.Y.transpose() * t.Y;
  scaled_spectrum(t, t.m == 6 ? model.length_scale_m : 1.0);
  return Status::kOk;
}

}  // namespace tandem::dynamics
