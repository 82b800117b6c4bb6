#pragma once
// Per-phase timing of a periodic task (STYLE.md 12): one histogram per phase
// of the cycle plus counters, filled by the RT thread, read by anyone.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "rt/histogram.hpp"

namespace tandem::rt {

enum class Phase : std::size_t { kWakeup, kReceive, kDynamics, kControl, kSend, kIpc, kCycle, kCount };
inline constexpr std::size_t kPhaseCount = static_cast<std::size_t>(Phase::kCount);

[[nodiscard]] std::string_view phase_name(Phase p) noexcept;

struct PhaseStats {
  /// Bin widths: wake-up latency 1 us (2 ms range), compute phases 50 ns (100 us range).
  void init() noexcept {
    for (std::size_t i = 0; i < kPhaseCount; ++i) {
      const auto p = static_cast<Phase>(i);
      hist[i].init(p == Phase::kWakeup || p == Phase::kCycle ? 1000U : 50U);
    }
  }
  /// RT-safe.
  void record(Phase p, std::int64_t ns) noexcept { hist[static_cast<std::size_t>(p)].record(ns); }
  [[nodiscard]] const Histogram& of(Phase p) const noexcept { return hist[static_cast<std::size_t>(p)]; }

  std::array<Histogram, kPhaseCount> hist;
};

}  // namespace tandem::rt
