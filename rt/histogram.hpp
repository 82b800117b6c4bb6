#pragma once
// Fixed-bin latency histogram filled by one RT thread without allocation or
// read-modify-write instructions (single writer: load + store), readable at
// any time from another thread or process (it may live in shm). Percentiles
// are computed on the non-RT side from a snapshot.
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace tandem::rt {

inline constexpr std::size_t kHistogramBins = 2048;

class Histogram {
 public:
  /// Sets the bin width; values >= bins * width land in the last bin (max is exact).
  void init(std::uint32_t bin_width_ns) noexcept { bin_width_ns_ = bin_width_ns == 0 ? 1 : bin_width_ns; }

  /// Records one value (negative values count as 0). Single writer. RT-safe.
  /// The width is read once: in shared memory another process may have
  /// written it, and 0 must not divide (it counts in the last bin).
  void record(std::int64_t ns) noexcept {
    const std::uint64_t v = ns < 0 ? 0 : static_cast<std::uint64_t>(ns);
    const std::uint32_t width = *static_cast<const volatile std::uint32_t*>(&bin_width_ns_);
    std::size_t bin = width == 0 ? kHistogramBins - 1 : static_cast<std::size_t>(v / width);
    if (bin >= kHistogramBins) bin = kHistogramBins - 1;
    bump(bins_[bin], 1);
    bump(count_, 1);
    bump(sum_ns_, v);
    if (v > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(v, std::memory_order_relaxed);
  }

  [[nodiscard]] std::uint32_t bin_width_ns() const noexcept { return bin_width_ns_; }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t bin(std::size_t i) const noexcept {
    return bins_[i].load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t max_ns() const noexcept { return max_ns_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t sum_ns() const noexcept { return sum_ns_.load(std::memory_order_relaxed); }

 private:
  static void bump(std::atomic<std::uint64_t>& a, std::uint64_t d) noexcept {
    a.store(a.load(std::memory_order_relaxed) + d, std::memory_order_relaxed);
  }
  std::uint32_t bin_width_ns_ = 1000;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> sum_ns_{0};
  std::atomic<std::uint64_t> max_ns_{0};
  std::atomic<std::uint64_t> bins_[kHistogramBins] = {};
};

/// Percentiles of a histogram (non-RT side).
struct Percentiles {
  std::uint64_t count = 0;
  double p50_ns = 0, p99_ns = 0, p999_ns = 0, max_ns = 0, mean_ns = 0;
};

/// Upper edge of the bin holding the p-quantile (conservative by < one bin),
/// capped at the exact max. Not RT-safe (reads 2048 bins; call off the RT thread).
[[nodiscard]] Percentiles percentiles(const Histogram& h) noexcept;
[[nodiscard]] double quantile_ns(const Histogram& h, double q) noexcept;

}  // namespace tandem::rt
