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

/// L (lower triangular, strict upper part zero) with A = L Lᵀ from the lower
/// triangle of A, and inv_diag = 1 / L_ii. false if A is not positive definite.
template <int N>
[[nodiscard]] bool cholesky_lower(const SquareN<N>& A, SquareN<N>& L,
                                  Eigen::Matrix<double, N, 1>& inv_diag) noexcept {
  L.setZero();
  for (int j = 0; j < N; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0)) return false;
    L(j, j) = std::sqrt(d);
    inv_diag[j] = 1.0 / L(j, j);
    for (int i = j + 1; i < N; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inv_diag[j];
    }
  }
  return true;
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
