#pragma once
// SimBus: a CAN bus in POSIX shared memory, shared by the controller, the
// simulated plant and the inspection tools, each attaching as a node.
//
// The wire model: every node has a transmit queue; whenever the wire is
// free, the pending frame with the lowest arbitration key wins (11-bit base
// id, then standard before extended, then the extended bits), occupies the
// wire for its exact bit count (bit stuffing from its content, CRC, IFS) at
// the configured bitrates, and is delivered to every other attached node
// whose filter accepts it, stamped with the bus time at its end of frame.
// Bus time follows CLOCK_MONOTONIC (kWall) or a clock set by the simulation
// (kLockStep). There is no bus daemon: whoever touches the bus (send,
// receive, tools) advances the wire up to "now" under a try-lock, so an RT
// caller never waits; if another process holds the lock it advances the
// wire for everyone.
//
// Lifecycle: SimBus::create() (owner, unlinks on destruction) or
// SimBus::open(); attach() a SimBusPort per node before the RT thread starts.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "drivers/can/bit_timing.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/sim_fault.hpp"

namespace tandem::drivers {

namespace simbus_detail {
struct Region;
}

enum class BusClock : std::uint8_t { kWall, kLockStep };

struct SimBusConfig {
  BusBitrates rates;  ///< nominal (and FD data) bitrate
  BusClock clock = BusClock::kWall;
  std::int64_t bus_off_restart_ns = 0;  ///< auto-restart after bus-off (0: only recover())
};

struct SimNodeStats {
  char name[32] = {};
  bool attached = false;
  BusState state = BusState::kErrorActive;
  std::uint32_t tec = 0;
  std::uint32_t rec = 0;
  std::uint64_t tx_frames = 0;  ///< frames that reached the wire and were received
  std::uint64_t tx_bits = 0;    ///< wire bits of those frames (incl. stuffing, IFS)
  std::uint64_t rx_frames = 0;  ///< frames delivered to this node
  std::uint64_t dropped = 0;    ///< frames lost to drop/silence faults or bus-off
  std::uint64_t tx_queue_full = 0;
  std::uint64_t rx_overruns = 0;
  std::uint64_t error_frames = 0;  ///< error frames this node saw on the wire
  std::uint64_t bus_off_count = 0;
};

struct SimBusStats {
  BusBitrates rates;
  BusClock clock = BusClock::kWall;
  std::int64_t now_ns = 0;
  std::int64_t since_ns = 0;  ///< start of the statistics window
  std::int64_t busy_ns = 0;   ///< wire busy time in the window
  std::uint64_t frames = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t bits = 0;
  std::vector<SimNodeStats> nodes;  ///< attached (or once attached) slots
  /// busy_ns / (now_ns - since_ns), 0..1.
  [[nodiscard]] double load() const noexcept {
    const std::int64_t span = now_ns - since_ns;
    return span > 0 ? static_cast<double>(busy_ns) / static_cast<double>(span) : 0.0;
  }
};

class SimBusPort;

class SimBus {
 public:
  static constexpr std::size_t kMaxNodes = 16;
  static constexpr std::size_t kTxDepth = 64;
  static constexpr std::size_t kRxDepth = 1024;
  static constexpr std::size_t kMaxFilters = 16;
  static constexpr std::size_t kMaxFaults = 16;
  /// Frames one advance() finishes at most (bounds the time an RT caller spends).
  static constexpr std::size_t kMaxFramesPerAdvance = 256;

  /// Creates (or replaces) /dev/shm/tandem-canbus-<name>; unlinked when the
  /// returned object is destroyed. @throws std::runtime_error on OS errors
  /// or a bad name.
  static std::unique_ptr<SimBus> create(const std::string& name, const SimBusConfig& config);
  /// Attaches to an existing bus. @throws std::runtime_error if it does not
  /// exist or its layout version differs from this build's.
  static std::unique_ptr<SimBus> open(const std::string& name);

  SimBus(const SimBus&) = delete;
  SimBus& operator=(const SimBus&) = delete;
  SimBus(SimBus&&) = delete;
  SimBus& operator=(SimBus&&) = delete;
  ~SimBus();

  /// A node port. `filters` empty = receive everything; `receive_errors`
  /// also delivers error frames (as CAN_RAW_ERR_FILTER would).
  /// @throws std::runtime_error if the name is taken or all slots are used.
  std::unique_ptr<SimBusPort> attach(const std::string& node_name, std::span<const CanFilter> filters = {},
                                     bool receive_errors = false);

  /// Lock-step clock: set the bus time (must not go backwards) and run the
  /// wire up to it. Ignored with kWall. RT-safe.
  void set_time_ns(std::int64_t t_ns) noexcept;
  /// Current bus time. RT-safe.
  [[nodiscard]] std::int64_t now_ns() const noexcept;
  /// Runs the wire up to now if the lock is free; returns false if another
  /// participant holds it (it advances the wire instead). RT-safe.
  bool advance() noexcept;

  /// Adds a fault (one-shot kinds act at once). Returns its slot, or -1 if
  /// the table is full. Not RT: spins on the lock.
  int inject(const FaultSpec& fault);
  void clear_faults();
  /// Clears bus-off / error-passive of a node (TEC = REC = 0).
  void recover(int node_slot);
  /// Slot of an attached node by name, -1 if none.
  [[nodiscard]] int node_slot(const std::string& node_name) const;

  [[nodiscard]] SimBusStats stats() const;
  void reset_stats();
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  SimBus(std::string name, simbus_detail::Region* region, bool owner);
  std::string name_;
  simbus_detail::Region* region_;
  bool owner_;
  friend class SimBusPort;
};

/// One node's view of the bus; implements CanBus. Detaches on destruction.
class SimBusPort final : public CanBus {
 public:
  ~SimBusPort() override;
  [[nodiscard]] CanStatus send(std::span<const CanFrame> frames, std::size_t& sent) noexcept override;
  [[nodiscard]] CanStatus receive(std::span<CanFrame> out, std::size_t& received) noexcept override;
  [[nodiscard]] BusHealth health() const noexcept override;
  [[nodiscard]] int slot() const noexcept { return slot_; }

 private:
  friend class SimBus;
  SimBusPort(SimBus& bus, int slot) : bus_(bus), slot_(slot) {}
  SimBus& bus_;
  int slot_;
};

/// Arbitration priority of a frame: lower wins. RT-safe.
[[nodiscard]] std::uint32_t arbitration_key(const CanFrame& f) noexcept;

}  // namespace tandem::drivers
