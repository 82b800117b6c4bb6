#pragma once
// Page faults and context switches of the calling thread (getrusage
// RUSAGE_THREAD). A system call itself: take it at the boundaries of the RT
// section, never inside a cycle. Over the section, major faults mean memory
// was not locked/prefaulted, minor faults mean first touches, and voluntary
// switches beyond one per cycle mean the thread blocked somewhere other than
// its clock_nanosleep (involuntary ones: it was preempted).
#include <cstdint>

namespace tandem::rt {

struct ThreadUsage {
  std::uint64_t minor_faults = 0;
  std::uint64_t major_faults = 0;
  std::uint64_t voluntary_switches = 0;
  std::uint64_t involuntary_switches = 0;
};

/// Usage of the calling thread since it started (zeros if unavailable).
[[nodiscard]] ThreadUsage thread_usage() noexcept;

[[nodiscard]] constexpr ThreadUsage operator-(const ThreadUsage& a, const ThreadUsage& b) noexcept {
  return {a.minor_faults - b.minor_faults, a.major_faults - b.major_faults,
          a.voluntary_switches - b.voluntary_switches, a.involuntary_switches - b.involuntary_switches};
}

}  // namespace tandem::rt
