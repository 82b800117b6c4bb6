#pragma once
// THEORY.md 3.3 steps 1–6 with compile-time sizes (n joints, m task rows),
// instantiated for every n from m to kMaxDof (m = 3, 6; detail/fixed_n.hpp),
// one joint count per file (op_space_fixed_*.cpp, through
// detail/task_fixed_decl.hpp); n < m takes the fixed-maximum-size path. The arm
// part for σ_w (arm_inverse_inertia_fixed) is instantiated for a 6-joint
// arm only; other arms take the fixed-maximum-size path there. Same
// quantities as task_quantities() and arm_inverse_inertia(); not a public API.
#include <limits>

#include "dynamics/detail/small_cholesky.hpp"
#include "dynamics/detail/smallest_eigenvalue.hpp"
#include "dynamics/detail/task_fixed_decl.hpp"
#include "dynamics/op_space.hpp"

namespace tandem::dynamics::detail {

/// Λ_s = M⁻¹ from the factor of M (all eigenvalues ≥ ε, so h(m) = 1/m in
/// every direction and the spectral form of step 5 reduces to the inverse).
template <int M>
[[nodiscard]] bool inverse_spd(const SquareN<M>& Ms, SquareN<M>& inv) noexcept {
  SquareN<M> L;
  Eigen::Matrix<double, M, 1> inv_diag;
  if (!cholesky_lower<M>(Ms, L, inv_diag)) return false;
  SquareN<M> Wt;  // (L⁻¹)ᵀ
  solve_lower_right<M, M>(L, inv_diag, SquareN<M>::Identity(), Wt);
  inv.noalias() = Wt.lazyProduct(Wt.transpose());  // symmetric by construction
  return true;
}

/// t.m_k when only its smallest entry m is known (the paths that skip the
/// full spectrum): m, then NaN.
template <int M>
void set_smallest_only(TaskSpace& t, double m) noexcept {
  t.m_k.setConstant(M, std::numeric_limits<double>::quiet_NaN());
  t.m_k[0] = m;
}

/// Unit eigenvector x of the symmetric positive definite Ms for its smallest
/// eigenvalue m1 (m1 < the next one, which the caller checked with a Sturm
/// count), by inverse iteration with the shift just below m1, where Ms − σI
/// is still positive definite, so the same Cholesky code applies and one or
/// two solves amplify the wanted direction by (m2 − σ)/(m1 − σ) ≫ 1. Returns
/// the Rayleigh quotient xᵀ Ms x in `rho`; false if the residual does not
/// reach rounding level (the caller then takes the full eigensolver).
template <int M>
[[nodiscard]] bool smallest_eigenvector(const SquareN<M>& Ms, double m1, Eigen::Matrix<double, M, 1>& x,
                                        double& rho) noexcept {
  using VecM = Eigen::Matrix<double, M, 1>;
  const double scale = Ms.trace();  // ≥ λ_max
  const double sigma = m1 - (1e-9 * m1 + 64.0 * 2.2e-16 * scale);
  SquareN<M> L;
  VecM inv_diag;
  if (!cholesky_lower<M>(Ms - sigma * SquareN<M>::Identity(), L, inv_diag)) return false;
  for (int i = 0; i < M; ++i) x[i] = 1.0 + 0.1 * i;  // generic start: not orthogonal to any axis
  x.normalize();
  for (int it = 0; it < 4; ++it) {
    // x ← (L Lᵀ)⁻¹ x: forward then back substitution, on x as a 1×M row.
    const Eigen::Matrix<double, 1, M> xt = x.transpose();
    Eigen::Matrix<double, 1, M> z, y;
    solve_lower_right<M, 1>(L, inv_diag, xt, z);
    solve_lower_transpose_right<M, 1>(L, inv_diag, z, y);
    x = y.transpose();
    x.normalize();
    const VecM Mx = Ms * x;
    rho = x.dot(Mx);
    if (it >= 1 && (Mx - rho * x).norm() <= 64.0 * 2.2e-16 * scale) return true;
  }
  return false;
}

/// Steps 4–5 on M = S Λ⁻¹ S, without the full eigen-decomposition where it
/// is not needed:
/// - every m_k ≥ ε: h(m) = 1/m in every direction and Λ_s = M⁻¹ (Cholesky);
///   only m_min is computed (tridiagonalization + Laguerre, reported every cycle);
/// - one direction below ε (the usual case near a singularity): with its unit
///   eigenvector u and m1, the deflated M̃ = M + (ε − m1) u uᵀ has the same
///   spectrum with m1 raised to ε, so it is as well conditioned as an
///   undamped M, and Λ_s = M̃⁻¹ + (h(m1) − 1/ε) u uᵀ. Both terms are of the
///   size of Λ_s: nothing cancels, however close to singular M is;
/// - otherwise (several directions below ε, or M not numerically positive
///   definite): Eigen's eigensolver and the spectral form itself.
template <int M>
void scaled_inverse(TaskSpace& t, const SquareN<M>& Ms, double eps, SquareN<M>& Lambda_s) noexcept {
  Eigen::Matrix<double, M, 1> d, e;
  tridiagonalize<M>(Ms, d, e);
  t.m_min = smallest_eigenvalue_tridiagonal<M>(d, e);
  t.damped = t.m_min < eps;
  if (!t.damped) {
    if (inverse_spd<M>(Ms, Lambda_s)) {
      set_smallest_only<M>(t, t.m_min);
      return;
    }
  } else if (t.m_min > 0.0 && eigenvalues_below<M>(d, e, eps) == 1) {
    Eigen::Matrix<double, M, 1> u;
    double m1 = t.m_min;
    if (smallest_eigenvector<M>(Ms, t.m_min, u, m1) && m1 > 0.0 && m1 < eps) {
      SquareN<M> Md = Ms;
      Md.noalias() += ((eps - m1) * u) * u.transpose();
      if (inverse_spd<M>(Md, Lambda_s)) {
        Lambda_s.noalias() += ((damped_inverse(m1, eps) - 1.0 / eps) * u) * u.transpose();
        t.m_min = m1;
        set_smallest_only<M>(t, m1);
        t.U.setConstant(M, M, std::numeric_limits<double>::quiet_NaN());
        // Element-wise: GCC 12 with AVX-512 (native preset) misreads the block
        // assignment's guarded 8-wide packet as an out-of-bounds read of u.
        for (int i = 0; i < M; ++i) t.U(i, 0) = u[i];
        return;
      }
    }
  }
  auto& eig = [&t]() -> auto& {
    if constexpr (M == 6) {
      return t.eig6;
    } else {
      return t.eig3;
    }
  }
  ();
  eig.compute(Ms, Eigen::ComputeEigenvectors);
  t.m_k = eig.eigenvalues();
  t.m_min = t.m_k[0];
  t.damped = t.m_min < eps;
  t.U = eig.eigenvectors();
  Eigen::Matrix<double, M, 1> h;
  for (int k = 0; k < M; ++k) h[k] = damped_inverse(t.m_k[k], eps);
  Lambda_s.noalias() = (eig.eigenvectors() * h.asDiagonal()).lazyProduct(eig.eigenvectors().transpose());
}

/// X ← S X S, S = diag(ℓ I3, I3) for a 6-D task (angular rows first), I for 3-D.
template <int M>
void scale_task(SquareN<M>& X, double length_scale_m) noexcept {
  if constexpr (M == 6) {
    X.template topRows<3>() *= length_scale_m;
    X.template leftCols<3>() *= length_scale_m;
  }
}

/// Steps 1–3 for an N-joint A and an M-row J: L with A = L Lᵀ, Yᵀ = (L⁻¹ Jᵀ)ᵀ
/// (transposed, m×n, so that every step works on m-vectors), Λ⁻¹ = Yᵀ Y
/// (symmetric by construction, A⁻¹ never formed) and M = S Λ⁻¹ S.
template <int N, int M>
struct InverseInertia {
  SquareN<N> L;
  Eigen::Matrix<double, N, 1> inv_diag;
  Eigen::Matrix<double, M, N> Yt;
  SquareN<M> Lambda_inv;
  SquareN<M> Ms;

  [[nodiscard]] bool compute(const SquareN<N>& A, const Eigen::Matrix<double, M, N>& J,
                             double length_scale_m) noexcept {
    if (!cholesky_lower<N>(A, L, inv_diag)) return false;
    solve_lower_right<N, M>(L, inv_diag, J, Yt);
    Lambda_inv = Yt.lazyProduct(Yt.transpose());
    Ms = Lambda_inv;
    scale_task<M>(Ms, length_scale_m);
    return true;
  }
};

template <int N, int M>
[[nodiscard]] Status task_quantities_fixed(const MatX& A_in, const VecX& b_in, const VecX& g_in,
                                           double length_scale_m, double effective_mass_cap_kg,
                                           TaskSpace& out) noexcept {
  using MatMN = Eigen::Matrix<double, M, N>;
  using VecN = Eigen::Matrix<double, N, 1>;
  const Eigen::Map<const VecN> b(b_in.data()), g(g_in.data());
  const MatMN J = out.J;
  InverseInertia<N, M> ii;
  if (!ii.compute(Eigen::Map<const SquareN<N>>(A_in.data()), J, length_scale_m))
    return Status::kNotPositiveDefinite;
  SquareN<M> Lambda;
  scaled_inverse<M>(out, ii.Ms, 1.0 / effective_mass_cap_kg, Lambda);
  scale_task<M>(Lambda, length_scale_m);
  // J̄ᵀ = (L⁻ᵀ Y Λ)ᵀ; μ = J̄ᵀ b − Λ J̇q̇; p = J̄ᵀ g (N on demand: null_space_projector).
  const MatMN LYt = Lambda.lazyProduct(ii.Yt);
  MatMN Jbar_t;
  solve_lower_transpose_right<N, M>(ii.L, ii.inv_diag, LYt, Jbar_t);
  const Eigen::Matrix<double, M, 1> Jdq = out.Jdot_qdot;
  out.Lambda_inv = ii.Lambda_inv;
  out.M_scaled = ii.Ms;
  out.Lambda = Lambda;
  out.Jbar = Jbar_t.transpose();
  out.mu = Jbar_t.lazyProduct(b) - Lambda.lazyProduct(Jdq);
  out.p = Jbar_t.lazyProduct(g);
  return Status::kOk;
}

/// arm_inverse_inertia() for an arm of NA joints (the last NA of A) and an
/// M-row task: Λ_m⁻¹ = J_m A_m⁻¹ J_mᵀ, M_scaled and m_min (no spectrum: σ_w
/// needs M_scaled only).
template <int NA, int M>
[[nodiscard]] Status arm_inverse_inertia_fixed(const MatX& A, const MatTX& J_task, double length_scale_m,
                                               TaskSpace& out) noexcept {
  const Eigen::Index n = A.rows();
  InverseInertia<NA, M> ii;
  if (!ii.compute(A.bottomRightCorner(NA, NA), J_task.block(0, n - NA, M, NA), length_scale_m))
    return Status::kNotPositiveDefinite;
  out.Lambda_inv = ii.Lambda_inv;
  out.M_scaled = ii.Ms;
  out.m_min = smallest_eigenvalue<M>(ii.Ms);
  set_smallest_only<M>(out, out.m_min);
  return Status::kOk;
}

}  // namespace tandem::dynamics::detail
