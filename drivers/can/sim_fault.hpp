#pragma once
// Faults the simulated bus can inject, from the API (tests) or from
// `tandem-canbus inject`. A fault matches frames by id (under a mask) and/or
// by transmitting node; `count` limits how many frames it hits.
#include <cstdint>

namespace tandem::drivers {

enum class FaultKind : std::uint8_t {
  kNone = 0,
  kDrop,          ///< the frame occupies the wire but no node receives it
  kCorrupt,       ///< the frame is destroyed at the CRC check: error frame, TEC += 8, retransmission
  kDelay,         ///< the frame enters arbitration delay_ns after it was queued
  kSilence,       ///< the node's frames never reach the wire (dropped at its controller)
  kBabble,        ///< the node floods the bus with frames of `id` (len `babble_len`) back to back
  kErrorPassive,  ///< one-shot: the node's TEC is set to 128 (error-passive)
  kBusOff,        ///< one-shot: the node goes bus-off (TEC 256)
  /// The node's interface is down (ip link set ... down): its sends fail
  /// (kBusOff, as SocketCAN's ENETDOWN), it receives nothing, and its
  /// health says link_down; until cleared.
  kLinkDown,
};

[[nodiscard]] const char* to_string(FaultKind k) noexcept;

inline constexpr std::int32_t kAnyNode = -1;
inline constexpr std::int32_t kForever = -1;

struct FaultSpec {
  FaultKind kind = FaultKind::kNone;
  std::int32_t node = kAnyNode;   ///< transmitting node slot (kAnyNode: any)
  std::uint32_t id = 0;           ///< frame id to match (babble: the id sent)
  std::uint32_t id_mask = 0;      ///< 0: match every id; 0x7FF/0x1FFFFFFF: exact id
  std::int64_t delay_ns = 0;      ///< kDelay
  std::int32_t count = kForever;  ///< frames to hit before the fault expires
  /// Drop, corrupt: hit one matching frame in every `every` (100: 1 % of
  /// them, the others pass); 1 = each one.
  std::int32_t every = 1;
  std::uint8_t babble_len = 8;  ///< kBabble payload length
};

}  // namespace tandem::drivers
