#pragma once
// Exit summary of tandem-rt: per-phase percentiles (computed here, on the
// non-RT side, from the RT thread's histograms), counters, and optionally the
// same as JSON (bench/rt-latency reads it).
#include <string>

#include "ipc/shm_layout.hpp"
#include "robot/control_loop.hpp"
#include "rt/rt_thread.hpp"

namespace tandem::apps {

struct RunFacts {
  std::string vehicle;
  rt::RtReport rights;
  double seconds = 0.0;  ///< wall time of the loop
};

/// Human-readable table (stdout at exit).
[[nodiscard]] std::string timing_summary(const RunFacts& run, const shm::TelemetryRegion& t,
                                         const robot::ControlLoop& loop);
/// The same facts as a JSON document.
[[nodiscard]] std::string timing_json(const RunFacts& run, const shm::TelemetryRegion& t,
                                      const robot::ControlLoop& loop);

}  // namespace tandem::apps
