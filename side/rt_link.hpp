#pragma once
// What tandem-side needs from tandem-rt, independent of how the shared memory
// is laid out: telemetry samples (already as LCM state), the timing
// statistics, the running gains and a way to hand it a new gain set.
// Every call is non-blocking for both sides.
#include <cstdint>
#include <string>

#include "gains/table.hpp"
#include "ipc/shm_layout.hpp"
#include "tandem/lcmt_state.hpp"
#include "tandem/lcmt_timing.hpp"

namespace tandem::side {

class RtLink {
 public:
  RtLink() = default;
  RtLink(const RtLink&) = delete;
  RtLink& operator=(const RtLink&) = delete;
  virtual ~RtLink() = default;

  /// Oldest telemetry sample not read yet, as a state message (vehicle name
  /// and side counters left to the caller); false if the ring is empty.
  [[nodiscard]] virtual bool pop_state(tandem::lcmt_state& out) = 0;

  /// Fills the RT part of a timing message: phases and percentiles, overruns,
  /// ring drops, allocation and lock counters.
  virtual void fill_timing(tandem::lcmt_timing& out) = 0;

  /// The gain set tandem-rt started with or last adopted, and its version.
  [[nodiscard]] virtual gains::GainValues running_gains(std::int64_t& version) = 0;

  /// Hands a validated gain set to the RT thread, which adopts it at a cycle
  /// boundary and echoes the returned version in lcmt_state.gains_version.
  [[nodiscard]] virtual std::int64_t write_gains(const gains::GainValues& gains) = 0;

  /// The cycle tandem-rt is in now (not the latest sample read): what a
  /// request's arrival is measured against. -1 if unknown.
  [[nodiscard]] virtual std::int64_t current_cycle() = 0;

  /// False once tandem-rt has gone (its heartbeat stopped or its pid died).
  [[nodiscard]] virtual bool rt_alive() = 0;

  /// The fault bits tandem-rt has latched now (not the latest sample read),
  /// so a fault is reported without waiting for the telemetry backlog.
  [[nodiscard]] virtual std::uint32_t current_faults() = 0;

  /// Asks the RT thread to stop (shm::StopRequest): it goes to the safe
  /// state in its next cycle, fault bit team-stop.
  virtual void request_stop(std::uint32_t reason) = 0;

  /// Hands a validated team task to tandem-rt (its main thread parses it
  /// again and gives it to the RT thread between cycles); returns its version.
  [[nodiscard]] virtual std::int64_t write_team(const shm::TeamMessage& message) = 0;
  /// tandem-rt's answer to the team task `request_seq`, once it has one:
  /// true, with `accepted` and its line in `detail`.
  [[nodiscard]] virtual bool team_result(std::uint64_t request_seq, bool& accepted, std::string& detail) = 0;
};

}  // namespace tandem::side
