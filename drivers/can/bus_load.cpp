#include "drivers/can/bus_load.hpp"

#include <array>
#include <cstdio>

#include "drivers/can/bit_timing.hpp"

namespace tandem::drivers {
namespace {

struct Adder {
  const BusConfig& bus;
  LoadRow& row;
  void frame(const char* what, std::uint32_t id, std::uint8_t len, bool fd, double per_cycle,
             bool extended = false) {
    const bool use_fd = fd && bus.fd;
    const FrameBits b = worst_case_frame_bits(len, extended || id > 0x7FF, use_fd, use_fd);
    const BusBitrates rates{bus.bitrate_bps, bus.fd ? bus.data_bitrate_bps : 0};
    row.frames_per_cycle += per_cycle;
    row.bits_per_cycle += per_cycle * b.total();
    row.us_per_cycle += per_cycle * static_cast<double>(frame_duration_ns(b, rates)) / 1000.0;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s 0x%03X %uB%s", row.frames.empty() ? "" : ", ", what, id, len,
                  use_fd ? " FD" : "");
    row.frames += buf;
  }
};

}  // namespace

double BusLoad::total_us() const noexcept {
  double t = 0;
  for (const auto& r : rows) t += r.us_per_cycle;
  return t;
}

std::vector<BusLoad> compute_bus_load(const BusLayout& layout) {
  std::vector<BusLoad> out;
  const double cycle_s = 1.0 / layout.cycle_hz;
  for (const BusConfig& b : layout.buses) {
    BusLoad bl;
    bl.bus = b.name;
    bl.cycle_us = cycle_s * 1e6;
    bl.limit = b.load_limit;
    LoadRow ctl;
    ctl.node = "(controller)";
    Adder{b, ctl}.frame("SYNC", b.sync_cob_id, 0, false, 1.0);
    bl.rows.push_back(ctl);
    for (const std::string& name : b.nodes) {
      const NodeConfig* n = layout.node(name);
      if (n == nullptr) continue;
      LoadRow row;
      row.node = n->name;
      Adder add{b, row};
      if (n->kind == NodeKind::kQdd) {
        std::array<QddFrameSpec, 8> specs{};
        const std::size_t k = qdd_cycle_frames(n->qdd, cycle_s, specs);
        for (std::size_t i = 0; i < k; ++i)
          add.frame(specs[i].name, specs[i].id, specs[i].len, specs[i].fd, specs[i].per_cycle,
                    specs[i].extended);
      } else if (n->kind == NodeKind::kFtSensor) {
        add.frame("A", n->ft.cob_id_a, ft_frame_len(n->ft), ft_frame_len(n->ft) > 8, 1.0);
        add.frame("B", n->ft.cob_id_b, ft_frame_len(n->ft), ft_frame_len(n->ft) > 8, 1.0);
      } else {
        add.frame("RPDO", n->pdo.rpdo.cob_id, n->pdo.rpdo.length(), n->pdo.rpdo.fd, 1.0);
        for (std::uint8_t i = 0; i < n->pdo.tpdo_count; ++i) {
          add.frame("TPDO", n->pdo.tpdo[i].cob_id, n->pdo.tpdo[i].length(), n->pdo.tpdo[i].fd, 1.0);
        }
        if (n->heartbeat_period_ms > 0) {
          const double share = cycle_s / (n->heartbeat_period_ms / 1000.0);
          add.frame("HB", kHeartbeatBase + n->node_id, 1, false, share > 1.0 ? 1.0 : share);
        }
      }
      bl.rows.push_back(row);
    }
    out.push_back(bl);
  }
  return out;
}

std::string format_load_table(const std::vector<BusLoad>& loads) {
  std::string s;
  char line[512];
  for (const BusLoad& b : loads) {
    std::snprintf(line, sizeof line, "bus %s: cycle %.0f us, worst-case frames at full stuffing\n",
                  b.bus.c_str(), b.cycle_us);
    s += line;
    std::snprintf(line, sizeof line, "  %-14s %8s %10s %10s %7s  %s\n", "node", "frames", "bits", "us", "%",
                  "frame list");
    s += line;
    for (const LoadRow& r : b.rows) {
      std::snprintf(line, sizeof line, "  %-14s %8.2f %10.1f %10.1f %6.1f%%  %s\n", r.node.c_str(),
                    r.frames_per_cycle, r.bits_per_cycle, r.us_per_cycle, 100.0 * r.us_per_cycle / b.cycle_us,
                    r.frames.c_str());
      s += line;
    }
    std::snprintf(line, sizeof line, "  %-14s %8s %10s %10.1f %6.1f%%  limit %.0f%%: %s\n", "total", "", "",
                  b.total_us(), 100.0 * b.load(), 100.0 * b.limit, b.ok() ? "OK" : "OVERLOADED");
    s += line;
  }
  return s;
}

bool all_within_limits(const std::vector<BusLoad>& loads) noexcept {
  for (const auto& b : loads) {
    if (!b.ok()) return false;
  }
  return true;
}

}  // namespace tandem::drivers
