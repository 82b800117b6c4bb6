#include "rt/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::rt {

double quantile_ns(const Histogram& h, double q) noexcept {
  // Sum the bins rather than trust count(): a concurrent reader may see the
  // bins and the count of slightly different moments.
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < kHistogramBins; ++i) total += h.bin(i);
  if (total == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total)));
  const std::uint64_t need = std::max<std::uint64_t>(rank, 1);
  std::uint64_t seen = 0;
  const auto max = static_cast<double>(h.max_ns());
  for (std::size_t i = 0; i < kHistogramBins; ++i) {
    seen += h.bin(i);
    if (seen >= need) {
      if (i == kHistogramBins - 1) return max;  // overflow bin: only the max is known
      return std::min(static_cast<double>((i + 1) * h.bin_width_ns()), max);
    }
  }
  return max;
}

Percentiles percentiles(const Histogram& h) noexcept {
  Percentiles p;
  p.count = h.count();
  p.p50_ns = quantile_ns(h, 0.50);
  p.p99_ns = quantile_ns(h, 0.99);
  p.p999_ns = quantile_ns(h, 0.999);
  p.max_ns = static_cast<double>(h.max_ns());
  p.mean_ns = p.count == 0 ? 0.0 : static_cast<double>(h.sum_ns()) / static_cast<double>(p.count);
  return p;
}

}  // namespace tandem::rt
