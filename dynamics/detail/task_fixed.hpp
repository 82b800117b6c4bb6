#pragma once
// THEORY.md 3.3 steps 1–6 with compile-time sizes (n joints, m task rows),
// instantiated in op_space.cpp for the robots we run (n = 6, 9; m = 3, 6);
// other n take the fixed-maximum-size path. Same quantities as
// task_quantities(); not a public API.
#include <limits>

#include "dynamics/detail/small_cholesky.hpp"
#include "dynamics/detail/smallest_eigenvalue.hpp"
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

/// Steps 4–5 on M = S Λ⁻¹ S. Away from the cap (every m_k ≥ ε) h(m) = 1/m in
/// every direction and Λ_s = M⁻¹ exactly, so only m_min is needed (reported
/// every cycle); the eigenvectors only when some direction is below ε.
template <int M>
void scaled_inverse(TaskSpace& t, const SquareN<M>& Ms, double eps, SquareN<M>& Lambda_s) noexcept {
  if (inverse_spd<M>(Ms, Lambda_s)) {
    // trace(M⁻¹) = Σ 1/m_k ≥ 1/m_min: a lower bound to start Newton from.
    t.m_min = smallest_eigenvalue<M>(Ms, 1.0 / Lambda_s.trace());
    t.damped = t.m_min < eps;
    if (!t.damped) {
      t.m_k.setConstant(std::numeric_limits<double>::quiet_NaN());  // not computed on this path
      t.m_k[0] = t.m_min;
      return;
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

template <int N, int M>
[[nodiscard]] Status task_quantities_fixed(const MatX& A_in, const VecX& b_in, const VecX& g_in,
                                           double length_scale_m, double effective_mass_cap_kg,
                                           TaskSpace& out) noexcept {
  using MatMN = Eigen::Matrix<double, M, N>;
  using VecN = Eigen::Matrix<double, N, 1>;
  const Eigen::Map<const SquareN<N>> A(A_in.data());
  const Eigen::Map<const VecN> b(b_in.data()), g(g_in.data());
  const MatMN J = out.J;
  SquareN<N> L;
  VecN inv_diag;
  if (!cholesky_lower<N>(A, L, inv_diag)) return Status::kNotPositiveDefinite;
  // Yᵀ = (L⁻¹ Jᵀ)ᵀ; Λ⁻¹ = Yᵀ Y (symmetric by construction, A⁻¹ never formed).
  // Transposed (m×n) so that every step works on m-vectors.
  MatMN Yt;
  solve_lower_right<N, M>(L, inv_diag, J, Yt);
  const SquareN<M> Lambda_inv = Yt.lazyProduct(Yt.transpose());
  // M = S Λ⁻¹ S, S = diag(ℓ I3, I3) for a 6-D task, I for 3-D.
  SquareN<M> Ms = Lambda_inv;
  if constexpr (M == 6) {
    Ms.template topRows<3>() *= length_scale_m;
    Ms.template leftCols<3>() *= length_scale_m;
  }
  SquareN<M> Lambda;
  scaled_inverse<M>(out, Ms, 1.0 / effective_mass_cap_kg, Lambda);
  if constexpr (M == 6) {
    Lambda.template topRows<3>() *= length_scale_m;
    Lambda.template leftCols<3>() *= length_scale_m;
  }
  // J̄ᵀ = (L⁻ᵀ Y Λ)ᵀ; μ = J̄ᵀ b − Λ J̇q̇; p = J̄ᵀ g; N = I − J̄ J.
  const MatMN LYt = Lambda.lazyProduct(Yt);
  MatMN Jbar_t;
  solve_lower_transpose_right<N, M>(L, inv_diag, LYt, Jbar_t);
  const Eigen::Matrix<double, M, 1> Jdq = out.Jdot_qdot;
  out.Y = Yt.transpose();
  out.Lambda_inv = Lambda_inv;
  out.M_scaled = Ms;
  out.Lambda = Lambda;
  out.Jbar = Jbar_t.transpose();
  out.mu = Jbar_t.lazyProduct(b) - Lambda.lazyProduct(Jdq);
  out.p = Jbar_t.lazyProduct(g);
  out.N = SquareN<N>::Identity() - Jbar_t.transpose().lazyProduct(J);
  return Status::kOk;
}

}  // namespace tandem::dynamics::detail
