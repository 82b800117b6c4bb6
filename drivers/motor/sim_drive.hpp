#pragma once
// The drive end of a CiA 402 node, for the simulated plant and the tests:
// answers NMT, SYNC (sends its TPDOs), RPDO (applies the controlword and
// keeps the targets), expedited SDO on a small object dictionary, and
// produces heartbeat and EMCY frames. The plant writes feedback values and
// reads targets.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/motor/cia402_node.hpp"

namespace tandem::drivers {

class SimulatedCia402Node {
 public:
  struct OdEntry {
    std::uint16_t index = 0;
    std::uint8_t subindex = 0;
    std::uint8_t size = 4;
    bool writable = true;
    std::uint32_t value = 0;
  };
  static constexpr std::size_t kMaxOdEntries = 24;

  explicit SimulatedCia402Node(const Cia402NodeConfig& config) noexcept;

  /// Handles one frame from the bus; writes any replies to `out` and
  /// returns how many. RT-safe.
  std::size_t on_frame(const CanFrame& f, std::span<CanFrame> out) noexcept;
  [[nodiscard]] CanFrame heartbeat() const noexcept { return encode_heartbeat(config_.node_id, nmt_); }
  /// Drive fault: EMCY frame to send; state goes to fault reaction. RT-safe.
  [[nodiscard]] CanFrame raise_fault(std::uint16_t error_code) noexcept;
  /// The drive's own SYNC-loss watchdog, on the plant's time (`now_ns`,
  /// called after each step): torque enabled and no SYNC for
  /// config.sync_timeout_ns since the last one (or since this watchdog first
  /// saw it enabled) = the abort-connection reaction of 0x6007 (0: none, as
  /// shipped; 1: fault; 2, 3: disable), true with the EMCY (0x8100,
  /// communication) in `emcy`. With 0x6007 = 1, as tandem-rt configures it,
  /// a controller that dies without a word (SIGKILL, a crash) leaves no
  /// torque applied. RT-safe.
  [[nodiscard]] bool sync_watchdog(std::int64_t now_ns, CanFrame& emcy) noexcept;
  static constexpr std::uint16_t kEmcySyncLost = 0x8100;
  /// A drive whose CiA 402 layer ignores every controlword that would take
  /// it out of operation-enabled (a firmware fault; tests of the safe
  /// stop's timeout). NMT and its own watchdog still act on it.
  void set_ignore_disable(bool on) noexcept { ignore_disable_ = on; }

  [[nodiscard]] Cia402Device& device() noexcept { return device_; }
  [[nodiscard]] NmtState nmt_state() const noexcept { return nmt_; }
  [[nodiscard]] PdoValues& feedback() noexcept { return feedback_; }
  [[nodiscard]] const PdoValues& targets() const noexcept { return targets_; }
  /// Adds an object (before use). False if the dictionary is full.
  bool add_object(const OdEntry& e) noexcept;
  [[nodiscard]] const OdEntry* object(std::uint16_t index, std::uint8_t subindex) const noexcept;

 private:
  /// The reaction of 0x6007 to a communication error, if torque is on: true
  /// and the EMCY to send in `emcy`.
  [[nodiscard]] bool abort_connection(CanFrame& emcy) noexcept;

  Cia402NodeConfig config_;
  Cia402Device device_;
  NmtState nmt_ = NmtState::kPreOperational;
  PdoValues feedback_;
  PdoValues targets_;
  std::array<OdEntry, kMaxOdEntries> od_{};
  std::size_t od_count_ = 0;
  bool ignore_disable_ = false;
  bool sync_pending_ = false;       ///< a SYNC arrived since the last watchdog call
  std::int64_t last_sync_ns_ = -1;  ///< plant time of the last SYNC (or of arming), -1 = unarmed
};

}  // namespace tandem::drivers
