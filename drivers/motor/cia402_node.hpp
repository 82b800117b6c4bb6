#pragma once
// Controller-side state of one CANopen CiA 402 node on the cycle: decodes
// its TPDOs, EMCY and heartbeat, runs the power state machine and encodes
// its RPDO. CstDrive (arm joint) and BaseDrive (holonomic base) add units.
#include <array>
#include <cstdint>

#include "drivers/can/frame.hpp"
#include "drivers/motor/canopen.hpp"
#include "drivers/motor/cia402.hpp"
#include "drivers/motor/pdo.hpp"

namespace tandem::drivers {

inline constexpr std::size_t kMaxTpdos = 4;

struct Cia402NodeConfig {
  std::uint8_t node_id = 1;
  PdoMapping rpdo;                         ///< controlword + targets
  std::array<PdoMapping, kMaxTpdos> tpdo;  ///< statusword + feedback
  std::uint8_t tpdo_count = 0;
  std::int64_t heartbeat_timeout_ns = 100'000'000;  ///< consumer time (0x1016); 0 = not monitored
  /// Drive side: operation enabled and no SYNC for this long = the drive's
  /// abort-connection reaction (0x6007 = 1: fault, torque off); 0 = off.
  std::int64_t sync_timeout_ns = 200'000'000;
};

class Cia402Node {
 public:
  explicit Cia402Node(const Cia402NodeConfig& config) noexcept : config_(config) {}

  /// Feeds one received frame; false if it is not this node's. `now_ns` is
  /// when it arrived: the caller passes the frame's own stamp where that is
  /// on the cycle's clock, so frames queued while the controller was held
  /// keep their age (heartbeat and feedback watchdogs). RT-safe.
  bool on_frame(const CanFrame& f, std::int64_t now_ns) noexcept;
  /// Starts a cycle: feedback received from now on counts as fresh. RT-safe.
  void begin_cycle() noexcept { fresh_mask_ = 0; }
  /// Every TPDO arrived since begin_cycle(). RT-safe.
  [[nodiscard]] bool feedback_complete() const noexcept;
  /// Some TPDO arrived since begin_cycle() (heartbeats and EMCY do not count). RT-safe.
  [[nodiscard]] bool any_feedback() const noexcept { return fresh_mask_ != 0; }
  /// No heartbeat for longer than the consumer time (or none yet after it). RT-safe.
  [[nodiscard]] bool heartbeat_expired(std::int64_t now_ns) const noexcept;
  /// Fills the controlword from the state machine and encodes the RPDO. RT-safe.
  [[nodiscard]] CanFrame encode_command(PdoValues& targets) noexcept;

  [[nodiscard]] const PdoValues& feedback() const noexcept { return feedback_; }
  [[nodiscard]] Cia402Master& master() noexcept { return master_; }
  [[nodiscard]] Cia402State state() const noexcept { return decode_statusword(statusword()); }
  [[nodiscard]] std::uint16_t statusword() const noexcept {
    return static_cast<std::uint16_t>(feedback_[PdoObject::kStatusword]);
  }
  [[nodiscard]] NmtState nmt_state() const noexcept { return nmt_; }
  /// Last EMCY and how many arrived; error_code 0 is "error reset".
  [[nodiscard]] const Emcy& last_emcy() const noexcept { return last_emcy_; }
  [[nodiscard]] std::uint64_t emcy_count() const noexcept { return emcy_count_; }
  /// An EMCY with an error code arrived, latched: its reset (error code 0)
  /// in the same cycle must not hide it (the last EMCY alone would). RT-safe.
  [[nodiscard]] bool emcy_error_seen() const noexcept { return emcy_error_seen_; }
  /// Arrival time (on_frame's now_ns) of the newest TPDO, 0 before the first. RT-safe.
  [[nodiscard]] std::int64_t last_feedback_ns() const noexcept { return last_feedback_ns_; }
  [[nodiscard]] const Cia402NodeConfig& config() const noexcept { return config_; }
  /// The drive left operation-enabled while the master wanted it enabled,
  /// into a state that is not a fault (quick stop, STO, a local disable):
  /// latched, like a fault; faults are reported by state() and EMCY. RT-safe.
  [[nodiscard]] bool dropped_out() const noexcept { return dropped_out_; }
  /// Arms the heartbeat consumer from `now_ns` (call when the node is started).
  void start_heartbeat_watch(std::int64_t now_ns) noexcept { watch_since_ns_ = now_ns; }

 private:
  Cia402NodeConfig config_;
  Cia402Master master_;
  PdoValues feedback_;
  std::uint32_t fresh_mask_ = 0;
  NmtState nmt_ = NmtState::kBootUp;
  bool heartbeat_seen_ = false;
  std::int64_t last_heartbeat_ns_ = 0;
  std::int64_t watch_since_ns_ = 0;
  Emcy last_emcy_;
  std::uint64_t emcy_count_ = 0;
  bool emcy_error_seen_ = false;
  std::int64_t last_feedback_ns_ = 0;
  bool reached_enabled_ = false;  ///< operation-enabled seen while the master wanted it
  bool dropped_out_ = false;
};

}  // namespace tandem::drivers
