#pragma once
// The vehicle's buses and nodes as plain data (filled from the vehicle file
// by vehicle/vehicle_can.cpp), and the pure check of their consistency.
// Configuration time only: strings and vectors are fine here.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/ft_sensor/ft_codec.hpp"
#include "drivers/motor/cia402_node.hpp"
#include "drivers/motor/drive_scaling.hpp"
#include "drivers/motor/qdd_drive.hpp"

namespace tandem::drivers {

/// The vehicles these layouts describe: a planar base (q0..q2 = x, y, θ)
/// carrying an arm of BusLayout::arm_joints joints (q3 on).
inline constexpr int kBaseCoordinates = 3;
/// Index in q of arm joint `joint` (1..arm_joints).
[[nodiscard]] constexpr std::size_t q_index_of_arm_joint(int joint) noexcept {
  return static_cast<std::size_t>(kBaseCoordinates - 1 + joint);
}

struct BusConfig {
  std::string name;
  std::string interface;  ///< "can0" (SocketCAN) or "sim:<name>" (SimBus)
  bool fd = false;
  std::uint32_t bitrate_bps = 1'000'000;  ///< nominal / arbitration bitrate
  std::uint32_t data_bitrate_bps = 0;     ///< FD data phase (FD only)
  double load_limit = 0.6;                ///< refuse to start above this worst-case load
  std::uint32_t sync_cob_id = 0x080;
  std::vector<std::string> nodes;  ///< names of the nodes on this bus
};

/// kQdd: an arm drive on a quasi-direct-drive protocol (NodeConfig::qdd.protocol).
enum class NodeKind : std::uint8_t { kCia402Cst, kBaseDrive, kFtSensor, kQdd };
/// An arm joint's drive, of any protocol.
[[nodiscard]] constexpr bool is_arm_drive(NodeKind k) noexcept {
  return k == NodeKind::kCia402Cst || k == NodeKind::kQdd;
}
[[nodiscard]] const char* to_string(NodeKind k) noexcept;

struct NodeConfig {
  std::string name;
  NodeKind kind = NodeKind::kCia402Cst;
  std::uint8_t node_id = 1;                 ///< CANopen node id (drives); QDD drives: qdd.id
  int joint = 0;                            ///< arm drives: arm joint 1..arm_joints it moves
  Cia402NodeConfig pdo;                     ///< drives: PDO mapping, heartbeat consumer time
  DriveScaling scaling;                     ///< arm drives
  std::uint32_t heartbeat_period_ms = 100;  ///< producer heartbeat time of the node
  FtSensorConfig ft;                        ///< F/T sensor
  QddConfig qdd;                            ///< QDD arm drives (kQdd)
};

struct BusLayout {
  double cycle_hz = 1000.0;
  int arm_joints = 0;  ///< joints of the vehicle's arm (the vehicle file's joint count - 3)
  std::vector<BusConfig> buses;
  std::vector<NodeConfig> nodes;
  [[nodiscard]] const NodeConfig* node(const std::string& name) const noexcept;
  [[nodiscard]] const BusConfig* bus_of(const std::string& node_name) const noexcept;
};

/// The bus carries CiA 402 nodes or the F/T sensor: the controller sends
/// NMT there (CiA 402 only), and the NMT identifier is reserved on it.
[[nodiscard]] bool has_canopen_nodes(const BusLayout& layout, const BusConfig& bus) noexcept;

/// One problem, with the dotted path of the offending field (the TOML
/// loader turns it into file:line).
struct LayoutIssue {
  std::string field;  ///< e.g. "nodes.j1.tpdo[0].cob_id"
  std::string reason;
  std::string allowed;
};

/// Every problem of the layout, in a stable order; empty if it is usable.
/// Checks: bitrates in range, nodes referenced by a bus exist and are on
/// exactly one bus, node ids unique per bus, no COB-ID used twice on a bus
/// (PDOs, SYNC, NMT, EMCY, SDO, heartbeat, F/T), PDO entries do not overlap,
/// fit the frame and carry the objects the node needs, arm drives name a
/// joint in 1..arm_joints and no joint has two.
[[nodiscard]] std::vector<LayoutIssue> validate_layout(const BusLayout& layout);

/// The vehicle's drive set: a drive for every arm joint 1..arm_joints, one
/// base drive, at most one F/T sensor. Apart from validate_layout, which a
/// partial layout (a test rig, one bus of several) passes.
[[nodiscard]] std::vector<LayoutIssue> validate_drive_set(const BusLayout& layout);

}  // namespace tandem::drivers
