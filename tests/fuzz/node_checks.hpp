#pragma once
// What every Cia402Node must do whatever its drive (CstDrive, BaseDrive)
// receives, shared by fuzz_cia402_node.cpp and fuzz_base_drive.cpp: take only
// its own frames, and command only controlwords of the power state machine,
// never "enable operation" while the master is disabled, and a fault reset
// only once per request (a faulted drive never comes back on its own).
#include <array>
#include <cstdint>

#include "drivers/motor/cia402_node.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace tandem::fuzz {

/// The ids the node listens to: its TPDOs, EMCY and heartbeat (read_frame
/// picks among them), plus another node's heartbeat, which it must refuse.
struct NodeIds {
  std::array<std::uint32_t, drivers::kMaxTpdos + 3> ids{};
  std::size_t count = 0;
};

inline NodeIds node_ids(const drivers::Cia402NodeConfig& c) noexcept {
  NodeIds n;
  for (std::uint8_t i = 0; i < c.tpdo_count; ++i) n.ids[n.count++] = c.tpdo[i].cob_id;
  n.ids[n.count++] = drivers::kEmcyBase + c.node_id;
  n.ids[n.count++] = drivers::kHeartbeatBase + c.node_id;
  n.ids[n.count++] = drivers::kHeartbeatBase + (c.node_id % 127U) + 1U;  // the next node's
  return n;
}

inline bool is_own_frame(const drivers::Cia402NodeConfig& c, const drivers::CanFrame& f) noexcept {
  for (std::uint8_t i = 0; i < c.tpdo_count; ++i) {
    if (f.id == c.tpdo[i].cob_id) return true;
  }
  return f.id == drivers::kEmcyBase + c.node_id || f.id == drivers::kHeartbeatBase + c.node_id;
}

/// Checks one RPDO from encode_command(); `reset_requested`: a fault reset was
/// asked for and not yet sent (cleared here when it is).
inline void check_command(const drivers::Cia402Node& node, bool enabled, const drivers::CanFrame& cmd,
                          bool& reset_requested) noexcept {
  namespace cw = drivers::controlword;
  const drivers::PdoMapping& rpdo = node.config().rpdo;
  FUZZ_CHECK(cmd.id == rpdo.cob_id && cmd.len == rpdo.length());
  drivers::PdoValues sent;
  FUZZ_CHECK(drivers::decode_pdo(rpdo, cmd, sent) && sent.has(drivers::PdoObject::kControlword));
  const std::int64_t word = sent[drivers::PdoObject::kControlword];
  FUZZ_CHECK(word == cw::kDisableVoltage || word == cw::kShutdown || word == cw::kSwitchOn ||
             word == cw::kEnableOperation || word == cw::kFaultReset);
  FUZZ_CHECK(enabled || word != cw::kEnableOperation);
  if (word == cw::kFaultReset) {
    FUZZ_CHECK(reset_requested);
    reset_requested = false;
  }
}

}  // namespace tandem::fuzz
