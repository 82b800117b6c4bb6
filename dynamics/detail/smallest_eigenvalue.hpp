#pragma once
// Smallest eigenvalue of a small symmetric positive definite matrix, without
// the full eigen-decomposition (which costs about 1.5 µs for 6×6 with Eigen):
// Householder reduction to tridiagonal form, then Laguerre's method on the
// characteristic polynomial from λ = 0 (a lower bound of an SPD matrix). For a polynomial with only
// real roots it climbs monotonically from the left to the smallest root, so
// no bracketing is needed; a cluster of roots slows it, hence the iteration
// cap. Also the Sturm count of eigenvalues below a bound. Not a public API.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace tandem::dynamics::detail {

/// Householder step K of the reduction: annihilates M(K+2.., K) with a
/// reflector on the trailing (N−K−1)-block, whose size is a compile-time
/// constant at every step (the block shrinks; full-size work on zero-padded
/// vectors costs twice as much).
template <int N, int K>
void tridiagonal_step(Eigen::Matrix<double, N, N>& M, Eigen::Matrix<double, N, 1>& e) noexcept {
  if constexpr (K + 2 < N) {
    constexpr int R = N - K - 1;
    using VecR = Eigen::Matrix<double, R, 1>;
    // Reflector H = I − β v vᵀ with H M(K+1.., K) = α e_1.
    VecR v = M.template block<R, 1>(K + 1, K);
    const double x2 = v.squaredNorm();
    const double x0 = v[0];
    const double alpha = x0 > 0.0 ? -std::sqrt(x2) : std::sqrt(x2);
    v[0] -= alpha;
    const double vv = x2 - 2.0 * alpha * x0 + alpha * alpha;
    if (vv > 0.0) {
      e[K] = alpha;
      // B ← H B H = B − v wᵀ − w vᵀ with p = β B v, w = p − (β vᵀp / 2) v.
      const double beta = 2.0 / vv;
      auto B = M.template block<R, R>(K + 1, K + 1);
      VecR w = beta * B.lazyProduct(v);
      w -= (0.5 * beta * v.dot(w)) * v;
      B -= v.lazyProduct(w.transpose()) + w.lazyProduct(v.transpose());
    } else {
      e[K] = x0;  // column already reduced
    }
    tridiagonal_step<N, K + 1>(M, e);
  }
}

/// Diagonal d and off-diagonal e (e[i] couples i and i+1) of a tridiagonal
/// matrix similar to the symmetric M (Householder reduction).
template <int N>
void tridiagonalize(Eigen::Matrix<double, N, N> M, Eigen::Matrix<double, N, 1>& d,
                    Eigen::Matrix<double, N, 1>& e) noexcept {
  e.setZero();
  tridiagonal_step<N, 0>(M, e);
  if constexpr (N >= 2) e[N - 2] = M(N - 1, N - 2);
  d = M.diagonal();
}

/// Smallest eigenvalue of the symmetric positive definite tridiagonal (d, e),
/// from λ = 0 (a tighter start saved one step and cost more to find, see
/// docs/performance.md). Laguerre's method on
/// the characteristic polynomial p(λ) = det(T − λI), whose value and first
/// two derivatives the three-term recurrence gives: for a polynomial with
/// only real roots it climbs monotonically from the left to the smallest
/// root and converges cubically there, 2–4 steps on the robots' task
/// matrices where Newton took 3–22 (measured). At most 32 steps.
template <int N>
[[nodiscard]] double smallest_eigenvalue_tridiagonal(const Eigen::Matrix<double, N, 1>& d,
                                                     const Eigen::Matrix<double, N, 1>& e) noexcept {
  constexpr double n = N;
  double lambda = 0.0;
  for (int it = 0; it < 32; ++it) {
    // p_k = (d_k − λ) p_{k−1} − e²_{k−1} p_{k−2}, differentiated twice in λ.
    double p0 = 1.0, p1 = d[0] - lambda, dp0 = 0.0, dp1 = -1.0, ddp0 = 0.0, ddp1 = 0.0;
    for (int k = 1; k < N; ++k) {
      const double e2 = e[k - 1] * e[k - 1];
      const double a = d[k] - lambda;
      const double p2 = a * p1 - e2 * p0;
      const double dp2 = a * dp1 - p1 - e2 * dp0;
      const double ddp2 = a * ddp1 - 2.0 * dp1 - e2 * ddp0;
      p0 = p1, p1 = p2, dp0 = dp1, dp1 = dp2, ddp0 = ddp1, ddp1 = ddp2;
    }
    if (!(p1 != 0.0)) break;  // on the root (or not finite)
    // G = p'/p = Σ 1/(λ − m_i) < 0 left of the roots; H = G² − p''/p = Σ 1/(λ − m_i)².
    const double inv_p = 1.0 / p1;
    const double G = dp1 * inv_p;
    if (!(G < 0.0))
      break;  // rounding put λ on or past the root: the other branch would climb to the next one
    const double H = G * G - ddp1 * inv_p;
    const double root = std::sqrt(std::max(0.0, (n - 1.0) * (n * H - G * G)));
    const double step = -n / (G - root);
    if (!(step > 4.0 * 2.2e-16 * lambda)) break;  // converged, or rounding crossed the root
    lambda += step;
    // Cubic convergence: after a step below 1e-8 λ the error left is far
    // below rounding, so the confirming evaluation is skipped.
    if (step < 1e-8 * lambda) break;
  }
  return lambda;
}

/// Number of eigenvalues of the symmetric tridiagonal (d, e) below x: the
/// negative pivots of T − x I = L D Lᵀ (Sylvester's law of inertia).
template <int N>
[[nodiscard]] int eigenvalues_below(const Eigen::Matrix<double, N, 1>& d,
                                    const Eigen::Matrix<double, N, 1>& e, double x) noexcept {
  const double tiny = 1e-300;
  int count = 0;
  double q = d[0] - x;
  for (int k = 0;; ++k) {
    if (q == 0.0) q = -tiny;  // a zero pivot: an eigenvalue at x counts as below
    count += q < 0.0 ? 1 : 0;
    if (k + 1 == N) break;
    q = d[k + 1] - x - e[k] * e[k] / q;
  }
  return count;
}

/// Smallest eigenvalue of the symmetric positive definite M.
template <int N>
[[nodiscard]] double smallest_eigenvalue(const Eigen::Matrix<double, N, N>& M) noexcept {
  Eigen::Matrix<double, N, 1> d, e;
  tridiagonalize<N>(M, d, e);
  return smallest_eigenvalue_tridiagonal<N>(d, e);
}

}  // namespace tandem::dynamics::detail
