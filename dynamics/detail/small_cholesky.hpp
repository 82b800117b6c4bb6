#pragma once
// Cholesky factor and triangular solves for matrices whose size is a
// compile-time constant (the 6- and 9-DOF robots, 3- and 6-D tasks). Written
// as fixed-length column operations, which the compiler unrolls and
// vectorizes; Eigen's LLT and triangular solvers work on run-time-sized
// blocks at these sizes. Not a public API.
#include <Eigen/Core>
#include <cmath>

namespace tandem::dynamics::detail {

template <int N>
using SquareN = Eigen::Matrix<double, N, N>;

/// Column J of the Cholesky factor and the columns after it. Every block
/// has a compile-time size (the trailing column shrinks with J), so each
/// column is one fixed-length dot product and one small fixed-size product.
template <int N, int J>
[[nodiscard]] bool cholesky_columns(const SquareN<N>& A, SquareN<N>& L,
                                    Eigen::Matrix<double, N, 1>& inv_diag) noexcept {
  if constexpr (J < N) {
    double d = A(J, J);
    if constexpr (J > 0) d -= L.template block<1, J>(J, 0).squaredNorm();
    if (!(d > 0.0)) return false;
    L(J, J) = std::sqrt(d);
    inv_diag[J] = 1.0 / L(J, J);
    if constexpr (J + 1 < N) {
      constexpr int R = N - J - 1;
      Eigen::Matrix<double, R, 1> s = A.template block<R, 1>(J + 1, J);
      if constexpr (J > 0)
        s -= L.template block<R, J>(J + 1, 0).lazyProduct(L.template block<1, J>(J, 0).transpose());
      L.template block<R, 1>(J + 1, J) = s * inv_diag[J];
    }
    return cholesky_columns<N, J + 1>(A, L, inv_diag);
  }
  return true;
}

/// L (lower triangular, strict upper part zero) with A = L Lᵀ from the lower
/// triangle of A, and inv_diag = 1 / L_ii. false if A is not positive definite.
template <int N>
[[nodiscard]] bool cholesky_lower(const SquareN<N>& A, SquareN<N>& L,
                                  Eigen::Matrix<double, N, 1>& inv_diag) noexcept {
  L.setZero();
  return cholesky_columns<N, 0>(A, L, inv_diag);
}

/// Z = (L⁻¹ Bᵀ)ᵀ, i.e. Z L ᵀ = B for B (M×N): forward substitution on the
/// columns of B, each an M-vector.
template <int N, int M>
void solve_lower_right(const SquareN<N>& L, const Eigen::Matrix<double, N, 1>& inv_diag,
                       const Eigen::Matrix<double, M, N>& B, Eigen::Matrix<double, M, N>& Z) noexcept {
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, M, 1> s = B.col(i);
    for (int k = 0; k < i; ++k) s -= L(i, k) * Z.col(k);
    Z.col(i) = s * inv_diag[i];
  }
}

/// Z = (L⁻ᵀ Bᵀ)ᵀ, i.e. Z L = B for B (M×N): back substitution on the columns of B.
template <int N, int M>
void solve_lower_transpose_right(const SquareN<N>& L, const Eigen::Matrix<double, N, 1>& inv_diag,
                                 const Eigen::Matrix<double, M, N>& B,
                                 Eigen::Matrix<double, M, N>& Z) noexcept {
  for (int i = N - 1; i >= 0; --i) {
    Eigen::Matrix<double, M, 1> s = B.col(i);
    for (int k = i + 1; k < N; ++k) s -= L(k, i) * Z.col(k);
    Z.col(i) = s * inv_diag[i];
  }
}

}  // namespace tandem::dynamics::detail
