#pragma once
// Expedited SDO transfers for start-up configuration (DESIGN.md: before the
// RT thread starts). Blocking by design; never call from the cycle.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "drivers/motor/canopen.hpp"

namespace tandem::drivers {

struct SdoTiming {
  std::int64_t timeout_ns = 100'000'000;  ///< per transfer (CiA 301 suggests tens of ms)
  /// Called between polls: sleep, or advance a lock-step simulated bus.
  std::function<void()> idle;
};

/// Reads an object of up to 4 bytes. Frames from other nodes that arrive
/// meanwhile are discarded (start-up only). @throws std::runtime_error naming
/// node, index:subindex and the abort code (hex) or the timeout.
[[nodiscard]] std::uint32_t sdo_read(CanBus& bus, std::uint8_t node_id, std::uint16_t index,
                                     std::uint8_t subindex, const SdoTiming& timing);

/// Writes `size` (1..4) bytes. @throws std::runtime_error as sdo_read.
void sdo_write(CanBus& bus, std::uint8_t node_id, std::uint16_t index, std::uint8_t subindex,
               std::uint32_t value, std::uint8_t size, const SdoTiming& timing);

/// Listens up to timing.timeout_ns for a heartbeat of `node_id` and returns
/// the NMT state it carries, or nothing (start-up diagnosis of a node that
/// did not answer an SDO: a stopped node answers none, yet still sends its
/// heartbeat). Other frames are discarded.
[[nodiscard]] std::optional<NmtState> heartbeat_state(CanBus& bus, std::uint8_t node_id,
                                                      const SdoTiming& timing);

/// "stopped", "operational", "pre-operational", "boot-up" (or "0x..").
[[nodiscard]] std::string nmt_state_name(NmtState s);

}  // namespace tandem::drivers
