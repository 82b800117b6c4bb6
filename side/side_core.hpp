#pragma once
// The work of tandem-side, one step at a time and without owning a thread:
// drain telemetry -> publish STATE (decimated) and FAULT events, answer GAINS
// requests (validate, hand to tandem-rt, ack with the cycle they took effect),
// publish TIMING at a fixed interval. main() calls step() in a loop and feeds
// received GAINS payloads to on_gains().
#include <lcm/lcm-cpp.hpp>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "gains/gate.hpp"
#include "side/rt_link.hpp"
#include "side/team_gate.hpp"
#include "tandem/lcmt_gains_ack.hpp"
#include "tandem/lcmt_state.hpp"
#include "tandem/lcmt_team_ack.hpp"
#include "tandem/lcmt_timing.hpp"

namespace tandem::side {

struct SideConfig {
  std::string vehicle;
  int decimation = 1;                       ///< publish every N-th cycle on _STATE
  std::int64_t timing_period_us = 100'000;  ///< _TIMING at 10 Hz
  std::int64_t ack_timeout_us = 200'000;    ///< RT must adopt gains within this, else not_applied
  double moving_threshold = 0.01;           ///< max |dq| (rad/s, m/s) above which the robot moves
  /// A sample judges "moving" only if it is at most this many cycles older
  /// than tandem-rt's current cycle: the backlog a restarted tandem-side
  /// drains is up to 4 s old and says nothing about now.
  std::int64_t fresh_cycles = 20;
  /// Samples published per step at most. step() runs about every 1 ms, so a
  /// backlog (after a restart the ring holds 4 s) drains at ~3 kHz instead of
  /// one burst of thousands of datagrams that overflows subscribers' socket
  /// buffers (measured: most of a 4096-sample burst lost on loopback).
  int max_per_step = 3;
  /// The other vehicles of this one's team (their instance names): a fault
  /// any of them publishes on TANDEM_<PEER>_FAULT stops this vehicle too
  /// (on_peer_fault), so a team never carries on with a member down.
  std::vector<std::string> team_peers;
};

struct SideCounters {
  std::int64_t published = 0;
  std::int64_t lcm_errors = 0;
  std::int64_t gains_accepted = 0;
  std::int64_t gains_rejected = 0;
  std::int64_t gains_auth_failed = 0;
  std::int64_t faults_published = 0;
  std::int64_t team_stops = 0;  ///< stops requested because a team peer faulted
  std::int64_t team_accepted = 0;
  std::int64_t team_rejected = 0;
};

class SideCore {
 public:
  /// `team`: the gate for team task requests (none: every request is refused as no_team).
  SideCore(SideConfig config, RtLink& rt, lcm::LCM& lcm, gains::GainsGate gate,
           std::optional<TeamGate> team = std::nullopt);

  /// Drains waiting samples (config.max_per_step at most), publishes every
  /// decimation-th one and every one whose fault bits differ from the
  /// sample before (the fault and the start of the safe stop are never
  /// decimated away), resolves pending acks and sends TIMING when due.
  /// `now_us` is CLOCK_REALTIME, `mono_us` CLOCK_MONOTONIC. Returns the
  /// samples taken (0: the ring is empty).
  int step(std::int64_t now_us, std::int64_t mono_us);
  /// When tandem-rt is gone: publishes the last sample taken if decimation
  /// skipped it (the end of the safe stop). Call once the ring is drained.
  void publish_last();

  /// One received payload on TANDEM_<VEHICLE>_GAINS.
  void on_gains(const void* data, std::size_t size, std::int64_t now_us, std::int64_t mono_us);

  /// One received payload on a team peer's TANDEM_<PEER>_FAULT: a fault of
  /// a peer in config.team_peers asks tandem-rt to stop (once). Anything
  /// else (another vehicle, bytes that are not an lcmt_fault) is ignored.
  void on_peer_fault(const void* data, std::size_t size);

  /// One received payload on TANDEM_<VEHICLE>_TEAM (tandem-team): checked by
  /// the team gate; a valid run is handed to tandem-rt, a valid stop stops
  /// it; every request is answered on TANDEM_<VEHICLE>_TEAM_ACK, a handed
  /// run once tandem-rt itself took or refused it (step(); not_adopted
  /// after config.ack_timeout_us x 5 without an answer).
  void on_team(const void* data, std::size_t size, std::int64_t now_us, std::int64_t mono_us);
  /// The peer whose fault stopped this vehicle, and what it said ("" if none).
  [[nodiscard]] const std::string& team_stop_cause() const noexcept { return team_stop_cause_; }

  /// CPU use of this process over the last timing interval, set by main().
  void set_cpu_percent(float pct) noexcept { cpu_percent_ = pct; }

  [[nodiscard]] const SideCounters& counters() const noexcept { return counters_; }

 private:
  struct PendingAck {
    tandem::lcmt_gains_ack ack;
    std::int64_t version = 0;
    std::int64_t deadline_mono_us = 0;
  };

  void publish_state(tandem::lcmt_state& s);
  void publish_faults(std::int64_t bits, std::int64_t cycle, std::int64_t now_us);
  void publish_timing(std::int64_t now_us);
  void send_ack(tandem::lcmt_gains_ack& ack, std::int64_t now_us);
  void count_verdict(gains::GainsReason r);

  SideConfig config_;
  RtLink& rt_;
  lcm::LCM& lcm_;
  gains::GainsGate gate_;
  std::string ch_state_, ch_timing_, ch_fault_, ch_ack_;

  gains::GainValues running_{};  // the gain set last handed to (or reported by) tandem-rt
  std::int64_t running_version_ = 0;
  std::int64_t seen_version_ = 0;  // gains_version in the latest sample
  std::int64_t last_cycle_ = -1;
  std::int64_t last_fault_bits_ = 0;
  std::int64_t prev_sample_faults_ = 0;  ///< fault bits of the sample taken before
  bool last_published_ = true;           ///< the last sample taken was published
  /// Until a fresh sample says otherwise (a restarted tandem-side knows
  /// nothing yet): gains allowed only at rest are refused.
  bool moving_ = true;
  std::int64_t next_timing_mono_us_ = 0;
  float cpu_percent_ = 0.0F;
  std::deque<PendingAck> pending_;
  std::string team_stop_cause_;
  std::optional<TeamGate> team_gate_;
  /// A valid team task handed over, waiting for tandem-rt's own answer.
  struct PendingTeam {
    tandem::lcmt_team_ack ack;
    std::uint64_t seq = 0;
    std::int64_t deadline_mono_us = 0;
  };
  std::deque<PendingTeam> pending_team_;
  void resolve_team(std::int64_t now_us, std::int64_t mono_us);
  void send_team_ack(tandem::lcmt_team_ack& ack, std::int64_t now_us);
  std::string ch_team_ack_;
  SideCounters counters_;
  // One sample object for every pop: its joint vectors keep their capacity,
  // so draining 1000 samples a second allocates nothing after the first.
  tandem::lcmt_state sample_{};
};

}  // namespace tandem::side
