#pragma once
// Smallest eigenvalue of a small symmetric positive definite matrix, without
// the full eigen-decomposition (which costs about 1.5 µs for 6×6 with Eigen):
// Householder reduction to tridiagonal form, then Newton's method on the
// characteristic polynomial from a lower bound. For a polynomial with only
// real roots Newton started left of the smallest root climbs monotonically to
// it, so no bracketing is needed; a cluster of equal roots slows it to linear
// convergence, hence the iteration cap. Not a public API.
#include <Eigen/Core>
#include <cmath>

namespace tandem::dynamics::detail {

/// Diagonal d and off-diagonal e (e[i] couples i and i+1) of a tridiagonal
/// matrix similar to the symmetric M. Works on the full matrix with
/// fixed-length vectors (zeros where a reflector does not reach).
template <int N>
void tridiagonalize(Eigen::Matrix<double, N, N> M, Eigen::Matrix<double, N, 1>& d,
                    Eigen::Matrix<double, N, 1>& e) noexcept {
  using VecN = Eigen::Matrix<double, N, 1>;
  e.setZero();
  for (int k = 0; k + 2 < N; ++k) {
    // Householder reflector H = I − β v vᵀ with H M(k+1.., k) = α e_1.
    VecN v = M.col(k);
    for (int i = 0; i <= k; ++i) v[i] = 0.0;
    const double x2 = v.squaredNorm();
    const double x0 = v[k + 1];
    const double alpha = x0 > 0.0 ? -std::sqrt(x2) : std::sqrt(x2);
    v[k + 1] -= alpha;
    const double vv = x2 - 2.0 * alpha * x0 + alpha * alpha;
    if (!(vv > 0.0)) {  // column already reduced
      e[k] = x0;
      continue;
    }
    e[k] = alpha;
    // M ← H M H = M − v wᵀ − w vᵀ with p = β M v, w = p − (β vᵀp / 2) v.
    const double beta = 2.0 / vv;
    VecN w = beta * (M * v);
    w -= (0.5 * beta * v.dot(w)) * v;
    M.noalias() -= v * w.transpose();
    M.noalias() -= w * v.transpose();
  }
  if constexpr (N >= 2) e[N - 2] = M(N - 1, N - 2);
  d = M.diagonal();
}

/// Smallest eigenvalue of the symmetric positive definite M, given a lower
/// bound 0 <= lower <= λ_min (e.g. 1 / trace(M⁻¹)). At most 64 Newton steps.
template <int N>
[[nodiscard]] double smallest_eigenvalue(const Eigen::Matrix<double, N, N>& M, double lower) noexcept {
  Eigen::Matrix<double, N, 1> d, e;
  tridiagonalize<N>(M, d, e);
  double lambda = lower;
  for (int it = 0; it < 64; ++it) {
    // p_k = (d_k − λ) p_{k−1} − e²_{k−1} p_{k−2}, and its derivative in λ.
    double p0 = 1.0, p1 = d[0] - lambda, dp0 = 0.0, dp1 = -1.0;
    for (int k = 1; k < N; ++k) {
      const double e2 = e[k - 1] * e[k - 1];
      const double p2 = (d[k] - lambda) * p1 - e2 * p0;
      const double dp2 = (d[k] - lambda) * dp1 - p1 - e2 * dp0;
      p0 = p1, p1 = p2, dp0 = dp1, dp1 = dp2;
    }
    // Left of the smallest root p > 0 and p' < 0 (N even or odd alike after the sign flip).
    const double step = -p1 / dp1;
    if (!(step > 4.0 * 2.2e-16 * lambda)) break;  // converged, or rounding crossed the root
    lambda += step;
  }
  return lambda;
}

}  // namespace tandem::dynamics::detail
