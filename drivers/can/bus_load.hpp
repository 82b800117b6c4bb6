#pragma once
// Bus-load proof (DESIGN.md "CAN bus budget"): every frame a cycle puts on
// each bus, at its worst-case length (all possible stuff bits, SYNC
// included), against the cycle time. tandem refuses a layout above a bus's
// load_limit and prints this table.
#include <string>
#include <vector>

#include "drivers/can/bus_layout.hpp"

namespace tandem::drivers {

struct LoadRow {
  std::string node;    ///< "(controller)" for SYNC
  std::string frames;  ///< e.g. "RPDO 0x201 4B, TPDO 0x181 6B, ..."
  double frames_per_cycle = 0.0;
  double bits_per_cycle = 0.0;  ///< worst case, incl. stuffing and IFS
  double us_per_cycle = 0.0;    ///< wire time at the bus's bitrates
};

struct BusLoad {
  std::string bus;
  double cycle_us = 0.0;
  double limit = 0.6;
  std::vector<LoadRow> rows;
  [[nodiscard]] double total_us() const noexcept;
  [[nodiscard]] double load() const noexcept { return cycle_us > 0 ? total_us() / cycle_us : 0.0; }
  [[nodiscard]] bool ok() const noexcept { return load() <= limit; }
};

/// Worst-case load of every bus. Heartbeats count with their share per
/// cycle (cycle / heartbeat period). Assumes a valid layout.
[[nodiscard]] std::vector<BusLoad> compute_bus_load(const BusLayout& layout);

/// The per-bus, per-node table, one verdict line per bus.
[[nodiscard]] std::string format_load_table(const std::vector<BusLoad>& loads);

[[nodiscard]] bool all_within_limits(const std::vector<BusLoad>& loads) noexcept;

}  // namespace tandem::drivers
