#pragma once
// A short cyclictest (rt-tests) on the control core: one thread, SCHED_FIFO
// 90, memory locked, pinned, one wake-up per period, as scripts/host-check
// runs it (docs/rt.md). Without the rights for SCHED_FIFO it runs at
// SCHED_OTHER and says so. Its --json output is parsed here, so the parser
// is tested on a captured file (tests/host/data/cyclictest/).
#include <cstdint>
#include <string>
#include <string_view>

namespace tandem::host {

struct CyclictestResult {
  bool ran = false;  ///< false: `error` says why (not installed, failed)
  std::string error;
  std::string sched;  ///< "SCHED_FIFO 90, memory locked" or "SCHED_OTHER (...)"
  bool fifo = false;
  int core = -1;
  std::int64_t period_us = 0;
  double seconds = 0.0;
  std::uint64_t wakeups = 0;           ///< cyclictest's cycle count
  std::uint64_t expected_wakeups = 0;  ///< seconds / period
  std::uint64_t lost_wakeups = 0;      ///< expected - counted, 0 if more
  std::uint64_t overflows = 0;         ///< wake-ups beyond the 20 ms histogram
  std::int64_t min_us = 0;
  std::int64_t p50_us = 0;
  std::int64_t p99_us = 0;
  std::int64_t p999_us = 0;
  std::int64_t max_us = 0;
  bool kernel_realtime = false;  ///< cyclictest's own sysinfo.realtime
};

/// Parses cyclictest's --json file (rt-tests >= 2.0, run with -h so that it
/// holds the histogram). A percentile is the upper edge of the 1 us bin that
/// holds it, counting wake-ups beyond the histogram as above every bin (then
/// it is the maximum), as scripts/host-check does. `seconds` <= 0: the
/// run's own -D from the file's command line; `fifo` is set from its -p.
/// @throws tandem::Error (kIo) if the text is not such a file.
[[nodiscard]] CyclictestResult parse_cyclictest_json(std::string_view json, std::int64_t period_us,
                                                     double seconds);

/// Runs cyclictest (from PATH) on `core` for `seconds`; SCHED_FIFO first,
/// SCHED_OTHER if that is refused. Never throws: a failure is `ran == false`.
[[nodiscard]] CyclictestResult run_cyclictest(int core, std::int64_t period_us, int seconds);

}  // namespace tandem::host
