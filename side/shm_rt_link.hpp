#pragma once
// RtLink over tandem-rt's two shm regions (ipc/shm_layout.hpp):
// pops the telemetry ring (tandem-side is its only consumer), reads the
// histograms and status counters, writes validated gain sets into the seqlock
// mailbox (tandem-side is its only writer).
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "ipc/shm_layout.hpp"
#include "rt/shm_region.hpp"
#include "side/rt_link.hpp"

namespace tandem::side {

class ShmRtLink final : public RtLink {
 public:
  /// Attaches to both regions of `vehicle`. `file_gains` are the vehicle
  /// file's gains, which tandem-rt runs until the mailbox is first written.
  /// @throws rt::ShmError (not found, layout mismatch, stale).
  ShmRtLink(const std::string& vehicle, const gains::GainValues& file_gains);

  bool pop_state(tandem::lcmt_state& out) override;
  void fill_timing(tandem::lcmt_timing& out) override;
  gains::GainValues running_gains(std::int64_t& version) override;
  std::int64_t write_gains(const gains::GainValues& gains) override;
  std::int64_t current_cycle() override;
  bool rt_alive() override;
  std::uint32_t current_faults() override;
  void request_stop(std::uint32_t reason) override;
  std::int64_t write_team(const shm::TeamMessage& message) override;
  bool team_result(std::uint64_t request_seq, bool& accepted, std::string& detail) override;

 private:
  rt::ShmRegion tele_shm_;
  rt::ShmRegion gains_shm_;
  shm::TelemetryRegion* tele_;
  shm::GainsRegion* gains_;
  gains::GainValues file_gains_;
  std::uint64_t request_seq_ = 0;
};

/// Attaches to tandem-rt of `vehicle`, retrying for up to `wait_s` while the
/// regions do not exist yet or are not initialised, and not after `stop`
/// turns true (a signal during the wait: nullptr = never).
/// @throws rt::ShmError when the wait ends, or at once on a layout mismatch.
[[nodiscard]] std::unique_ptr<RtLink> attach_rt(const std::string& vehicle,
                                                const gains::GainValues& file_gains, double wait_s,
                                                const std::atomic<bool>* stop = nullptr);

}  // namespace tandem::side
