#pragma once
// sin and cos of one angle together, inline. The joint transforms of every
// pass need both for each revolute joint; the libm sincos call per joint was
// about 20 % of an arm RNEA (perf). Cody–Waite reduction to |r| <= π/4 with
// π/2 split in three parts (the first two with 33 significant bits, so k·P1
// and k·P2 are exact for |k| < 2^20), then the Taylor series of sin and cos,
// whose omitted terms are below 1e-18 there: within about 1 ulp of libm (a
// unit test bounds it). Outside |x| < 1e6 rad it defers to libm. Not a
// public API.
#include <cmath>
#include <cstdint>

namespace tandem::dynamics::detail {

[[gnu::always_inline]] inline void sin_cos(double x, double& s, double& c) noexcept {
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kP1 = 0x1.921fb54400000p+0;  // π/2 = P1 + P2 + P3
  constexpr double kP2 = 0x1.0b4611a600000p-34;
  constexpr double kP3 = 0x1.3198a2e037073p-69;
  constexpr double kRound = 0x1.8p52;  // x + kRound − kRound rounds x to an integer (|x| < 2^51)
  if (!(std::abs(x) < 1e6)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double k = (x * kTwoOverPi + kRound) - kRound;
  const double r = ((x - k * kP1) - k * kP2) - k * kP3;
  // sin r = r + r z Σ_j s_j z^j, cos r = 1 + z Σ_j c_j z^j (z = r², j ≤ 7,
  // Taylor), each sum by Estrin's scheme: Horner's 16 dependent multiply-adds
  // were most of a joint transform's latency (perf); Estrin needs four levels.
  const double z = r * r, z2 = z * z, z4 = z2 * z2;
  const double sin_sum = ((-1.0 / 6 + z * (1.0 / 120)) + z2 * (-1.0 / 5040 + z * (1.0 / 362880))) +
                         z4 * ((-1.0 / 39916800 + z * (1.0 / 6227020800.0)) +
                               z2 * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)));
  const double cos_sum = ((-0.5 + z * (1.0 / 24)) + z2 * (-1.0 / 720 + z * (1.0 / 40320))) +
                         z4 * ((-1.0 / 3628800 + z * (1.0 / 479001600.0)) +
                               z2 * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0)));
  const double sr = r + r * z * sin_sum;
  const double cr = 1.0 + z * cos_sum;
  switch (static_cast<std::int64_t>(k) & 3) {
    case 0:
      s = sr, c = cr;
      break;
    case 1:
      s = cr, c = -sr;
      break;
    case 2:
      s = -sr, c = -cr;
      break;
    default:
      s = -cr, c = sr;
      break;
  }
}

}  // namespace tandem::dynamics::detail
