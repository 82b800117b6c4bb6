// The dynamics library's own numerical kernels against references:
// sin_cos against libm, the Sturm count and the smallest-eigenvalue Newton
// against Eigen's eigensolver, and the single-direction damped inverse of
// THEORY.md 3.3 step 5 against the full spectral form.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "dynamics/detail/sin_cos.hpp"
#include "dynamics/detail/task_fixed.hpp"

namespace tandem::dynamics {
namespace {

using Mat6d = Eigen::Matrix<double, 6, 6>;

TEST(SinCos, WithinTwoUlpOfLibmOverTheJointRange) {
  std::mt19937_64 rng(3);
  double worst_s = 0.0, worst_c = 0.0;
  const auto check = [&](double x) {
    double s = 0.0, c = 0.0;
    detail::sin_cos(x, s, c);
    // Absolute error in units of the ulp of 1 (|sin|, |cos| <= 1; near a zero
    // the libm value itself is only that accurate relative to x's rounding).
    worst_s = std::max(worst_s, std::abs(s - std::sin(x)) / std::numeric_limits<double>::epsilon());
    worst_c = std::max(worst_c, std::abs(c - std::cos(x)) / std::numeric_limits<double>::epsilon());
  };
  std::uniform_real_distribution<double> wide(-200.0, 200.0), tiny(-1e-6, 1e-6);
  for (int i = 0; i < 2'000'000; ++i) check(wide(rng));
  for (int i = 0; i < 100'000; ++i) check(tiny(rng));
  for (int k = -400; k <= 400; ++k) {  // the quadrant boundaries, where the reduction matters most
    const double x = k * std::numbers::pi / 4;
    check(x);
    check(std::nextafter(x, 1e9));
    check(std::nextafter(x, -1e9));
  }
  check(0.0);
  check(3e6);  // beyond the reduction's range: libm
  EXPECT_LE(worst_s, 2.0);
  EXPECT_LE(worst_c, 2.0);
  RecordProperty("worst_sin_ulp", std::to_string(worst_s));
  RecordProperty("worst_cos_ulp", std::to_string(worst_c));
}

/// A random SPD 6×6 with eigenvalues `m` (ascending).
Mat6d spd_with(const Eigen::Matrix<double, 6, 1>& m, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Mat6d X;
  for (int i = 0; i < 36; ++i) X(i) = g(rng);
  const Eigen::HouseholderQR<Mat6d> qr(X);
  const Mat6d Q = qr.householderQ();
  return Q * m.asDiagonal() * Q.transpose();
}

TEST(Spectrum, SturmCountAndNewtonMatchEigen) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-8.0, 2.0);
  for (int t = 0; t < 2000; ++t) {
    Eigen::Matrix<double, 6, 1> m;
    for (int i = 0; i < 6; ++i) m[i] = std::pow(10.0, u(rng));
    std::sort(m.begin(), m.end());
    const Mat6d M = spd_with(m, rng);
    const Eigen::SelfAdjointEigenSolver<Mat6d> es(M);
    Eigen::Matrix<double, 6, 1> d, e;
    detail::tridiagonalize<6>(M, d, e);
    const double lmin = detail::smallest_eigenvalue_tridiagonal<6>(d, e);
    EXPECT_NEAR(lmin, es.eigenvalues()[0], 1e-13 * es.eigenvalues()[5]) << t;
    for (const double x : {1e-6, 1e-3, 0.5, 10.0}) {
      int below = 0;
      for (int i = 0; i < 6; ++i) below += es.eigenvalues()[i] < x ? 1 : 0;
      EXPECT_EQ(detail::eigenvalues_below<6>(d, e, x), below) << t << " at " << x;
    }
  }
}

/// Λ_s = U diag(h(m_k)) Uᵀ with Eigen's eigensolver: the reference form of
/// step 5, in double or in long double (the truth for a given M).
template <typename T>
Eigen::Matrix<T, 6, 6> spectral_damped_inverse(const Eigen::Matrix<T, 6, 6>& M, T eps) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<T, 6, 6>> es(M);
  Eigen::Matrix<T, 6, 1> h;
  for (int k = 0; k < 6; ++k) {
    const T m = es.eigenvalues()[k];
    h[k] = m >= eps ? 1 / m : (m > 0 ? m / (eps * eps) : T(0));
  }
  return es.eigenvectors() * h.asDiagonal() * es.eigenvectors().transpose();
}

/// Steps 4–5 as the library runs them on the fixed-size path.
Mat6d library_damped_inverse(const Mat6d& M, double eps, TaskSpace& ts) {
  ts.resize(6, 6);
  Mat6d L;
  detail::scaled_inverse<6>(ts, M, eps, L);
  return L;
}

TEST(DampedInverse, OneDirectionBelowTheCapIsAsAccurateAsTheSpectralForm) {
  using Mat6l = Eigen::Matrix<long double, 6, 6>;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double eps = 1e-3;
  int single_path = 0;
  double worst = 0.0, sum2 = 0.0, sum2_eigen = 0.0;
  constexpr int kCases = 3000;
  for (int t = 0; t < kCases; ++t) {
    // m1 from just below ε down to 1e-12 ε; the rest from 1.5 ε to 1.5e4 ε.
    Eigen::Matrix<double, 6, 1> m;
    m[0] = eps * std::pow(10.0, -12.0 * u(rng)) * 0.999;
    for (int i = 1; i < 6; ++i) m[i] = eps * 1.5 * std::pow(10.0, 4.0 * u(rng));
    std::sort(m.begin(), m.end());
    const Mat6d M = spd_with(m, rng);
    TaskSpace ts;
    const Mat6d L = library_damped_inverse(M, eps, ts);
    ASSERT_TRUE(ts.damped);
    single_path += std::isnan(ts.m_k[1]) ? 1 : 0;
    // Against the long-double spectral form of the same M; Eigen's double
    // solver measured the same way is the bar.
    const Mat6l truth = spectral_damped_inverse<long double>(M.cast<long double>(), eps);
    const auto rel = [&](const Mat6d& X) {
      return static_cast<double>((X.cast<long double>() - truth).norm() / truth.norm());
    };
    const double r = rel(L), r_eigen = rel(spectral_damped_inverse<double>(M, eps));
    worst = std::max(worst, r);
    sum2 += r * r;
    sum2_eigen += r_eigen * r_eigen;
    EXPECT_NEAR(ts.m_min, m[0], 1e-14 * m[5]) << t;
  }
  const double rms = std::sqrt(sum2 / kCases), rms_eigen = std::sqrt(sum2_eigen / kCases);
  std::printf(
      "single-direction path in %d of %d cases; error vs long double: RMS %.2e (Eigen's solver %.2e), "
      "worst %.2e\n",
      single_path, kCases, rms, rms_eigen, worst);
  EXPECT_GE(single_path, kCases - kCases / 50);  // the full eigensolver is the exception
  EXPECT_LE(rms, rms_eigen);                     // measured: 3.9e-11 vs 9.0e-11
  EXPECT_LE(worst, 1e-8);                        // measured: 1.8e-9 (Eigen's: 3.6e-9)
}

TEST(DampedInverse, TwoDirectionsBelowTheCapTakeTheFullSpectralForm) {
  std::mt19937_64 rng(19);
  const double eps = 1e-3;
  Eigen::Matrix<double, 6, 1> m;
  m << 1e-5, 4e-4, 2e-3, 0.1, 1.0, 5.0;
  const Mat6d M = spd_with(m, rng);
  TaskSpace ts;
  const Mat6d L = library_damped_inverse(M, eps, ts);
  EXPECT_TRUE(ts.damped);
  EXPECT_FALSE(std::isnan(ts.m_k[1]));  // the whole spectrum was computed
  EXPECT_LE((L - spectral_damped_inverse<double>(M, eps)).norm() / L.norm(), 1e-13);
}

}  // namespace
}  // namespace tandem::dynamics
