#pragma once
// The bus as the control cycle sees it: batched, non-blocking send and
// receive of classical and FD frames, and the controller's error state.
// SocketCanBus (a real interface) and SimBusPort (a node on the simulated
// bus) implement it, so the code above cannot tell them apart.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

/// Acceptance filter as in SocketCAN: (frame.id & mask) == (id & mask).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

/// ISO 11898-1 fault confinement state of this node's controller.
enum class BusState : std::uint8_t { kErrorActive, kErrorPassive, kBusOff };

[[nodiscard]] const char* to_string(BusState s) noexcept;

enum class CanStatus : std::uint8_t {
  kOk,
  kTxQueueFull,  ///< some frames were not queued (ENOBUFS / simulated queue full): never waited on
  kBusOff,       ///< controller is bus-off: nothing sent
  kNotActive,    ///< the bus was not activated (lifecycle)
  kIoError,      ///< unexpected OS error (errno kept by the implementation)
};

[[nodiscard]] const char* to_string(CanStatus s) noexcept;

/// Error counters and state, as the controller reports them.
struct BusHealth {
  BusState state = BusState::kErrorActive;
  std::uint16_t tx_error_count = 0;  ///< TEC
  std::uint16_t rx_error_count = 0;  ///< REC
  std::uint64_t error_frames = 0;    ///< error frames seen
  std::uint64_t tx_queue_full = 0;   ///< frames refused because the tx queue was full
  std::uint64_t rx_overruns = 0;     ///< frames lost because the rx queue was full
  std::uint64_t bus_off_count = 0;   ///< times the node went bus-off
  /// The interface is down (SocketCAN: ENETDOWN on a send or a receive;
  /// clears with the next frame sent): nothing goes out, nothing comes in.
  bool link_down = false;
};

class CanBus {
 public:
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;
  CanBus(CanBus&&) = delete;
  CanBus& operator=(CanBus&&) = delete;
  virtual ~CanBus() = default;

  /// Queues frames in order; `sent` is how many were accepted (a prefix).
  /// Returns kTxQueueFull rather than waiting when the queue fills. RT-safe.
  [[nodiscard]] virtual CanStatus send(std::span<const CanFrame> frames, std::size_t& sent) noexcept = 0;

  /// Moves up to out.size() received frames (oldest first, stamp_ns set)
  /// into `out`; `received` may be 0. Never waits. RT-safe.
  [[nodiscard]] virtual CanStatus receive(std::span<CanFrame> out, std::size_t& received) noexcept = 0;

  /// Error state and counters. RT-safe.
  [[nodiscard]] virtual BusHealth health() const noexcept = 0;
};

}  // namespace tandem::drivers
