#pragma once
// Absolute-deadline periodic clock: clock_nanosleep(CLOCK_MONOTONIC,
// TIMER_ABSTIME), so the period never drifts with the work done per cycle.
//
// Overrun policy (documented in docs/rt.md): a cycle overruns when it ends at
// or after the next deadline. The clock then SKIPS the missed periods and
// sleeps to the first deadline still in the future; it never runs back-to-
// back cycles to catch up. Overruns and skipped periods are counted; `limit`
// consecutive overruns raise overrun_fault(), which the application maps to
// the safe stop.
#include <cstdint>

namespace tandem::rt {

struct NextDeadline {
  std::int64_t deadline_ns = 0;
  std::uint32_t skipped = 0;  ///< periods skipped (0: on time)
};

/// The policy as a pure function: the first deadline after `now_ns` on the
/// grid prev + k * period, k >= 1. RT-safe.
[[nodiscard]] NextDeadline next_deadline(std::int64_t prev_deadline_ns, std::int64_t now_ns,
                                         std::int64_t period_ns) noexcept;

/// The overrun bookkeeping of the policy, separate from the clock so it can
/// be checked without real time. RT-safe.
class OverrunCounter {
 public:
  explicit OverrunCounter(int limit) noexcept : limit_(limit) {}
  /// One wake-up; `skipped` periods were missed before it (0: on time).
  void account(std::uint32_t skipped) noexcept {
    if (skipped == 0) {
      consecutive_ = 0;
      return;
    }
    ++overruns_;
    skipped_ += skipped;
    ++consecutive_;
  }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_; }
  [[nodiscard]] std::uint64_t skipped_periods() const noexcept { return skipped_; }
  [[nodiscard]] int consecutive() const noexcept { return consecutive_; }
  [[nodiscard]] bool fault() const noexcept { return consecutive_ >= limit_; }

 private:
  int limit_;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_ = 0;
  int consecutive_ = 0;
};

struct Tick {
  std::uint64_t cycle = 0;       ///< 0, 1, 2, ... (skipped periods do not count)
  std::int64_t deadline_ns = 0;  ///< CLOCK_MONOTONIC deadline this cycle woke for
  std::int64_t wake_ns = 0;      ///< when it actually woke
  std::int64_t latency_ns = 0;   ///< wake - deadline
  std::uint32_t skipped = 0;     ///< periods skipped before this cycle
  bool overrun = false;          ///< the previous cycle overran
};

/// CLOCK_MONOTONIC now in ns. RT-safe (vDSO).
[[nodiscard]] std::int64_t monotonic_ns() noexcept;
/// CLOCK_REALTIME now in ns since the epoch (the team clock). RT-safe (vDSO).
[[nodiscard]] std::int64_t realtime_ns() noexcept;

class PeriodicClock {
 public:
  PeriodicClock(std::int64_t period_ns, int overrun_limit) noexcept
      : period_ns_(period_ns), counter_(overrun_limit) {}

  /// First deadline one period from now. RT-safe.
  void start() noexcept;
  /// The grid where deadline + `grid_offset_ns` is a multiple of the
  /// period; the first deadline is its next point after now. With the
  /// offset CLOCK_REALTIME − CLOCK_MONOTONIC, every process (and every
  /// vehicle whose clock is synchronized) wakes on the same instants, so the
  /// cycles of a team's controllers are in phase. RT-safe.
  void start_aligned(std::int64_t grid_offset_ns) noexcept;
  /// Sleeps until the next deadline (see the policy above). RT-safe.
  [[nodiscard]] Tick wait() noexcept;

  [[nodiscard]] std::int64_t period_ns() const noexcept { return period_ns_; }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return counter_.overruns(); }
  [[nodiscard]] std::uint64_t skipped_periods() const noexcept { return counter_.skipped_periods(); }
  /// Grid periods from start() to the last deadline woken for: every one of
  /// them either ran a cycle or was counted as skipped.
  [[nodiscard]] std::uint64_t grid_periods() const noexcept {
    return static_cast<std::uint64_t>((deadline_ns_ - origin_ns_) / period_ns_);
  }
  [[nodiscard]] int consecutive_overruns() const noexcept { return counter_.consecutive(); }
  [[nodiscard]] bool overrun_fault() const noexcept { return counter_.fault(); }

 private:
  std::int64_t period_ns_;
  OverrunCounter counter_;
  std::int64_t deadline_ns_ = 0;
  std::int64_t origin_ns_ = 0;
  std::uint64_t cycle_ = 0;
};

}  // namespace tandem::rt
