#include "drivers/can/bus_layout.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "drivers/motor/moteus_codec.hpp"
#include "drivers/motor/odrive_codec.hpp"

namespace tandem::drivers {
namespace {

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%03X", v);
  return buf;
}

// One COB-ID use, for the duplicate check.
struct CobUse {
  std::uint32_t id;
  std::string field;
};

void cob_uses(const NodeConfig& n, std::vector<CobUse>& out) {
  const std::string p = "nodes." + n.name;
  if (n.kind == NodeKind::kFtSensor) {
    out.push_back({n.ft.cob_id_a, p + ".cob_id_a"});
    out.push_back({n.ft.cob_id_b, p + ".cob_id_b"});
    out.push_back({n.ft.cob_id_command, p + ".cob_id_command"});
    return;
  }
  if (n.kind == NodeKind::kQdd) {
    const QddConfig& q = n.qdd;
    switch (q.protocol) {
      case QddProtocol::kMit:
        out.push_back({q.id, p + ".node_id (MIT command)"});  // the replies' host id: once per bus
        break;
      case QddProtocol::kMoteus:
        // 29-bit requests; a reply's id fits 11 bits for servo ids < 8.
        if (moteus_reply_id(q.id, q.host_id) <= 0x7FF)
          out.push_back({moteus_reply_id(q.id, q.host_id), p + ".node_id (moteus reply)"});
        break;
      case QddProtocol::kOdrive:
        // The node's whole block: every id node << 5 | cmd is a CANSimple
        // command to it or a message from it (node 4's 0x00 is the SYNC).
        for (std::uint8_t cmd = 0; cmd < 32; ++cmd)
          out.push_back({odrive_id(q.id, cmd), p + ".node_id (ODrive id " + hex(odrive_id(q.id, cmd)) + ")"});
        break;
    }
    return;
  }
  out.push_back({n.pdo.rpdo.cob_id, p + ".rpdo.cob_id"});
  for (std::uint8_t i = 0; i < n.pdo.tpdo_count; ++i) {
    out.push_back({n.pdo.tpdo[i].cob_id, p + ".tpdo[" + std::to_string(i) + "].cob_id"});
  }
  out.push_back({kEmcyBase + n.node_id, p + ".node_id (EMCY)"});
  out.push_back({kSdoTxBase + n.node_id, p + ".node_id (SDO response)"});
  out.push_back({kSdoRxBase + n.node_id, p + ".node_id (SDO request)"});
  out.push_back({kHeartbeatBase + n.node_id, p + ".node_id (heartbeat)"});
}

void check_mapping(const PdoMapping& m, bool to_node, bool bus_fd, const std::string& field,
                   std::vector<LayoutIssue>& issues) {
  const std::uint32_t max_len = (m.fd && bus_fd) ? 64 : 8;
  if (m.fd && !bus_fd) issues.push_back({field + ".fd", "FD PDO on a classical bus", "fd = false"});
  if (m.cob_id == 0 || m.cob_id > 0x7FF)
    issues.push_back({field + ".cob_id", "out of range: " + hex(m.cob_id), "0x001..0x7FF"});
  if (m.count == 0) issues.push_back({field + ".map", "empty mapping", "at least one object"});
  for (std::uint8_t i = 0; i < m.count; ++i) {
    const PdoEntry& a = m.entries[i];
    const PdoObjectInfo& ia = info(a.object);
    const std::string fe = field + ".map[" + std::to_string(i) + "]";
    if (ia.to_node != to_node) {
      issues.push_back({fe, std::string(ia.name) + " cannot be mapped in a " + (to_node ? "RPDO" : "TPDO"),
                        to_node ? "controller-to-node objects" : "node-to-controller objects"});
    }
    if (a.offset + std::uint32_t{ia.bytes} > max_len) {
      issues.push_back({fe,
                        std::string(ia.name) + " ends at byte " + std::to_string(a.offset + ia.bytes) +
                            " beyond the frame",
                        "payload <= " + std::to_string(max_len) + " bytes"});
    }
    for (std::uint8_t j = 0; j < i; ++j) {
      const PdoEntry& b = m.entries[j];
      const PdoObjectInfo& ib = info(b.object);
      const bool overlap = a.offset < b.offset + ib.bytes && b.offset < a.offset + ia.bytes;
      if (overlap) {
        issues.push_back({fe,
                          std::string("overlapping mapping: ") + ia.name + " (bytes " +
                              std::to_string(a.offset) + ".." + std::to_string(a.offset + ia.bytes - 1) +
                              ") overlaps " + ib.name + " (bytes " + std::to_string(b.offset) + ".." +
                              std::to_string(b.offset + ib.bytes - 1) + ")",
                          "disjoint byte ranges"});
      }
      if (a.object == b.object) issues.push_back({fe, std::string(ia.name) + " mapped twice", ""});
    }
  }
}

bool mapped(const Cia402NodeConfig& c, PdoObject o, bool rpdo) {
  auto in = [o](const PdoMapping& m) {
    for (std::uint8_t i = 0; i < m.count; ++i) {
      if (m.entries[i].object == o) return true;
    }
    return false;
  };
  if (rpdo) return in(c.rpdo);
  for (std::uint8_t i = 0; i < c.tpdo_count; ++i) {
    if (in(c.tpdo[i])) return true;
  }
  return false;
}

void check_required(const NodeConfig& n, std::vector<LayoutIssue>& issues) {
  std::vector<PdoObject> rx{PdoObject::kControlword};
  std::vector<PdoObject> tx{PdoObject::kStatusword};
  if (n.kind == NodeKind::kCia402Cst) {
    rx.push_back(PdoObject::kTargetTorque);
    tx.push_back(PdoObject::kPositionActual);
    tx.push_back(PdoObject::kVelocityActual);
  } else {
    rx.insert(rx.end(), {PdoObject::kBaseForceX, PdoObject::kBaseForceY, PdoObject::kBaseMomentZ});
    tx.insert(tx.end(), {PdoObject::kBaseX, PdoObject::kBaseY, PdoObject::kBaseTheta, PdoObject::kBaseVx,
                         PdoObject::kBaseVy, PdoObject::kBaseWz});
  }
  for (PdoObject o : rx) {
    if (!mapped(n.pdo, o, true))
      issues.push_back({"nodes." + n.name + ".rpdo", std::string("missing ") + info(o).name, ""});
  }
  for (PdoObject o : tx) {
    if (!mapped(n.pdo, o, false))
      issues.push_back({"nodes." + n.name + ".tpdo", std::string("missing ") + info(o).name, ""});
  }
}

}  // namespace

const char* to_string(NodeKind k) noexcept {
  switch (k) {
    case NodeKind::kCia402Cst:
      return "cia402_cst";
    case NodeKind::kBaseDrive:
      return "base_drive";
    case NodeKind::kFtSensor:
      return "ft_sensor";
    case NodeKind::kQdd:
      return "qdd";
  }
  return "?";
}

const NodeConfig* BusLayout::node(const std::string& name) const noexcept {
  for (const auto& n : nodes) {
    if (n.name == name) return &n;
  }
  return nullptr;
}

const BusConfig* BusLayout::bus_of(const std::string& node_name) const noexcept {
  for (const auto& b : buses) {
    for (const auto& n : b.nodes) {
      if (n == node_name) return &b;
    }
  }
  return nullptr;
}

bool has_canopen_nodes(const BusLayout& layout, const BusConfig& bus) noexcept {
  for (const std::string& nn : bus.nodes) {
    const NodeConfig* n = layout.node(nn);
    if (n != nullptr && n->kind != NodeKind::kQdd) return true;
  }
  return false;
}

namespace {
/// A QDD drive's own fields, and what its protocol needs of its bus.
void check_qdd(const NodeConfig& n, const BusConfig& b, std::vector<LayoutIssue>& issues) {
  const QddConfig& q = n.qdd;
  const std::string p = "nodes." + n.name;
  const auto positive = [&](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) issues.push_back({p + "." + field, "must be positive", "> 0"});
  };
  positive(q.gear_ratio, "gear_ratio");
  positive(q.torque_limit_Nm, "torque_limit_Nm");
  positive(q.watchdog_s, "watchdog_ms");
  switch (q.protocol) {
    case QddProtocol::kMit:
      positive(q.mit.p_max_rad, "p_max_rad");
      positive(q.mit.v_max_rad_s, "v_max_rad_s");
      positive(q.mit.kp_max_Nm_rad, "kp_max");
      positive(q.mit.kd_max_Nms_rad, "kd_max");
      positive(q.mit.t_max_Nm, "t_max_Nm");
      if (q.torque_limit_Nm > q.mit.t_max_Nm)
        issues.push_back({p + ".torque_limit_Nm",
                          "above the MIT torque range t_max_Nm = " + std::to_string(q.mit.t_max_Nm),
                          "<= t_max_Nm"});
      if (q.mit_kd_Nms_rad < 0.0 || q.mit_kd_Nms_rad > q.mit.kd_max_Nms_rad)
        issues.push_back(
            {p + ".kd_Nms_rad", "out of range: " + std::to_string(q.mit_kd_Nms_rad), "0..kd_max"});
      if (q.mit_reply_len < 6 || q.mit_reply_len > 8)
        issues.push_back({p + ".reply_bytes", "out of range: " + std::to_string(q.mit_reply_len), "6..8"});
      if (q.id == q.host_id)
        issues.push_back({p + ".node_id", "equals host_id " + std::to_string(q.host_id),
                          "a CAN id other than the replies' host_id"});
      break;
    case QddProtocol::kMoteus:
      if (!b.fd)
        issues.push_back({p + ".type",
                          "moteus frames are CAN FD (up to 64 bytes), bus " + b.name + " is classical",
                          "a bus with fd = true"});
      if (q.id < 1 || q.id > 126)
        issues.push_back(
            {p + ".node_id", "out of range: " + std::to_string(q.id), "1..126 (127 = broadcast)"});
      if (q.host_id > 127)
        issues.push_back({p + ".host_id", "out of range: " + std::to_string(q.host_id), "0..127"});
      break;
    case QddProtocol::kOdrive:
      if (q.id > 63) issues.push_back({p + ".node_id", "out of range: " + std::to_string(q.id), "0..63"});
      // Only the heartbeat tells the axis state: a disable must be
      // confirmed within the safe stop's 200 ms, and the consumer must not
      // fire between two heartbeats.
      if (q.heartbeat_ms > 50)
        issues.push_back({p + ".heartbeat_ms", "too slow: " + std::to_string(q.heartbeat_ms) + " ms",
                          "1..50 (the heartbeat confirms a disable; the safe stop waits 200 ms)"});
      if (q.heartbeat_timeout_ns != 0 &&
          q.heartbeat_timeout_ns < 2 * std::int64_t{q.heartbeat_ms} * 1'000'000)
        issues.push_back(
            {p + ".heartbeat_timeout_ms",
             std::to_string(q.heartbeat_timeout_ns / 1'000'000) + " ms is less than two heartbeats",
             "0 (off) or >= 2 x heartbeat_ms"});
      break;
  }
}

/// A node that sends CAN FD frames (an FD PDO, a 32-bit F/T sensor, moteus).
bool sends_fd(const NodeConfig& n, const BusConfig& b) noexcept {
  if (!b.fd) return false;
  if (n.kind == NodeKind::kQdd) return n.qdd.protocol == QddProtocol::kMoteus;
  if (n.kind == NodeKind::kFtSensor) return ft_frame_len(n.ft) > 8;
  if (n.pdo.rpdo.fd) return true;
  for (std::uint8_t i = 0; i < n.pdo.tpdo_count; ++i)
    if (n.pdo.tpdo[i].fd) return true;
  return false;
}

/// What the QDD protocols need of the other nodes on their bus.
void check_qdd_bus(const BusLayout& layout, const BusConfig& b, const std::vector<CobUse>& cobs,
                   std::vector<LayoutIssue>& issues) {
  std::string fd_node;
  for (const std::string& nn : b.nodes) {
    const NodeConfig* n = layout.node(nn);
    if (n != nullptr && fd_node.empty() && sends_fd(*n, b)) fd_node = nn;
  }
  for (const std::string& nn : b.nodes) {
    const NodeConfig* n = layout.node(nn);
    if (n == nullptr || n->kind != NodeKind::kQdd) continue;
    const std::string p = "nodes." + nn;
    const QddConfig& q = n->qdd;
    // MIT and ODrive controllers are classical CAN 2.0: an FD frame on
    // their bus is a form error to them, and their error frames destroy it.
    if (q.protocol != QddProtocol::kMoteus && !fd_node.empty()) {
      issues.push_back({p + ".type",
                        std::string(to_string(q.protocol)) + " drives are classical CAN; " + fd_node +
                            " sends CAN FD frames on bus " + b.name,
                        "a bus without FD frames"});
    }
    // moteus takes any frame whose low id byte is its id (or 0x7F,
    // broadcast) as addressed to it: the registers would be written from
    // another node's payload.
    if (q.protocol == QddProtocol::kMoteus) {
      for (const CobUse& c : cobs) {
        const std::uint32_t low = c.id & 0xFFU;
        if (low == q.id || low == 0x7FU)
          issues.push_back({c.field,
                            hex(c.id) + " is addressed to moteus servo " + std::to_string(q.id) + " (" + nn +
                                ") on bus " + b.name +
                                ": moteus takes every id whose low byte is its own or 0x7F",
                            "an id whose low byte is no servo id on the bus"});
      }
    }
  }
}
}  // namespace

std::vector<LayoutIssue> validate_layout(const BusLayout& layout) {
  std::vector<LayoutIssue> issues;
  if (!(layout.cycle_hz >= 1.0 && layout.cycle_hz <= 10'000.0)) {
    issues.push_back({"rt.rate_hz", "out of range: " + std::to_string(layout.cycle_hz), "1..10000"});
  }
  std::map<std::string, std::string> bus_of_node;
  for (const BusConfig& b : layout.buses) {
    const std::string p = "buses." + b.name;
    if (b.bitrate_bps < 10'000 || b.bitrate_bps > 1'000'000) {
      issues.push_back(
          {p + ".bitrate", "bitrate out of range: " + std::to_string(b.bitrate_bps), "10000..1000000"});
    }
    if (b.fd) {
      if (b.data_bitrate_bps < b.bitrate_bps || b.data_bitrate_bps > 8'000'000) {
        issues.push_back({p + ".data_bitrate",
                          "data bitrate out of range: " + std::to_string(b.data_bitrate_bps),
                          std::to_string(b.bitrate_bps) + "..8000000"});
      }
    } else if (b.data_bitrate_bps != 0) {
      issues.push_back({p + ".data_bitrate", "set on a classical bus", "only with fd = true"});
    }
    if (!(b.load_limit > 0.0 && b.load_limit <= 1.0)) {
      issues.push_back(
          {p + ".load_limit", "out of range: " + std::to_string(b.load_limit), "0 < limit <= 1"});
    }
    std::set<unsigned> ids;
    std::vector<CobUse> cobs{{b.sync_cob_id, p + ".sync_cob_id"}};
    if (has_canopen_nodes(layout, b)) cobs.push_back({kNmtCobId, p + " (NMT)"});
    std::set<unsigned> mit_hosts;  // the MIT replies' id, shared by the drives that answer it
    for (std::size_t i = 0; i < b.nodes.size(); ++i) {
      const std::string& nn = b.nodes[i];
      const std::string fi = p + ".nodes[" + std::to_string(i) + "]";
      const NodeConfig* n = layout.node(nn);
      if (n == nullptr) {
        issues.push_back({fi, "unknown node '" + nn + "'", "a name defined under [nodes]"});
        continue;
      }
      if (auto [it, fresh] = bus_of_node.emplace(nn, b.name); !fresh) {
        issues.push_back({fi, "node '" + nn + "' is also on bus " + it->second, "one bus per node"});
        continue;
      }
      if (n->kind == NodeKind::kQdd) {
        check_qdd(*n, b, issues);
        const unsigned key = static_cast<unsigned>(n->qdd.protocol) << 8 | n->qdd.id;
        if (!ids.insert(1000U + key).second) {
          issues.push_back({"nodes." + nn + ".node_id",
                            "duplicate " + std::string(to_string(n->qdd.protocol)) + " id " +
                                std::to_string(n->qdd.id) + " on bus " + b.name,
                            ""});
        }
        if (n->qdd.protocol == QddProtocol::kMit && mit_hosts.insert(n->qdd.host_id).second)
          cobs.push_back({n->qdd.host_id, "nodes." + nn + ".host_id (MIT replies)"});
      } else if (n->kind != NodeKind::kFtSensor) {
        if (n->node_id < 1 || n->node_id > 127) {
          issues.push_back(
              {"nodes." + nn + ".node_id", "out of range: " + std::to_string(n->node_id), "1..127"});
        } else if (!ids.insert(n->node_id).second) {
          issues.push_back({"nodes." + nn + ".node_id",
                            "duplicate node id " + std::to_string(n->node_id) + " on bus " + b.name, ""});
        }
        check_mapping(n->pdo.rpdo, true, b.fd, "nodes." + nn + ".rpdo", issues);
        for (std::uint8_t t = 0; t < n->pdo.tpdo_count; ++t) {
          check_mapping(n->pdo.tpdo[t], false, b.fd, "nodes." + nn + ".tpdo[" + std::to_string(t) + "]",
                        issues);
        }
        check_required(*n, issues);
      } else {
        if (n->ft.channel_bytes != 2 && n->ft.channel_bytes != 4) {
          issues.push_back({"nodes." + nn + ".channel_bits",
                            "unsupported width: " + std::to_string(8 * n->ft.channel_bytes), "16 or 32"});
        } else if (ft_frame_len(n->ft) > 8 && !b.fd) {
          issues.push_back({"nodes." + nn + ".channel_bits",
                            "32-bit channels need 14-byte frames, bus " + b.name + " is classical",
                            "16, or put the sensor on an FD bus"});
        }
        if (!(n->ft.counts_per_N > 0.0) || !(n->ft.counts_per_Nm > 0.0)) {
          issues.push_back({"nodes." + nn + ".counts_per_N", "must be positive", "> 0"});
        }
      }
      cob_uses(*n, cobs);
    }
    check_qdd_bus(layout, b, cobs, issues);
    std::map<std::uint32_t, std::string> seen;
    for (const CobUse& c : cobs) {
      if (auto [it, fresh] = seen.emplace(c.id, c.field); !fresh) {
        issues.push_back(
            {c.field, "duplicate COB-ID " + hex(c.id) + " on bus " + b.name + " (also " + it->second + ")",
             "unique per bus"});
      }
    }
  }
  std::map<int, std::string> drive_of_joint;
  for (const NodeConfig& n : layout.nodes) {
    if (is_arm_drive(n.kind) && (n.joint < 1 || n.joint > layout.arm_joints)) {
      issues.push_back({"nodes." + n.name + ".joint", "out of range: " + std::to_string(n.joint),
                        "1.." + std::to_string(layout.arm_joints) + " (the arm's joints)"});
    } else if (is_arm_drive(n.kind)) {
      if (auto [it, fresh] = drive_of_joint.emplace(n.joint, n.name); !fresh) {
        issues.push_back({"nodes." + n.name + ".joint",
                          "joint " + std::to_string(n.joint) + " is also driven by " + it->second,
                          "one drive per joint"});
      }
    }
    if (bus_of_node.count(n.name) == 0) {
      issues.push_back({"nodes." + n.name, "node is on no bus", "listed in one buses.<name>.nodes"});
    }
    if (n.kind == NodeKind::kCia402Cst) {
      const DriveScaling& s = n.scaling;
      const std::string p = "nodes." + n.name;
      if (!(s.counts_per_rev > 0)) issues.push_back({p + ".counts_per_rev", "must be positive", "> 0"});
      if (!(s.gear_ratio > 0)) issues.push_back({p + ".gear_ratio", "must be positive", "> 0"});
      if (!(s.torque_constant_Nm_A > 0))
        issues.push_back({p + ".torque_constant_Nm_A", "must be positive", "> 0"});
      if (!(s.rated_torque_Nm > 0)) issues.push_back({p + ".rated_torque_Nm", "must be positive", "> 0"});
    }
  }
  return issues;
}

std::vector<LayoutIssue> validate_drive_set(const BusLayout& layout) {
  std::vector<LayoutIssue> issues;
  std::set<int> driven;
  std::vector<std::string> base_drives, ft_sensors;
  for (const NodeConfig& n : layout.nodes) {
    if (is_arm_drive(n.kind)) driven.insert(n.joint);
    if (n.kind == NodeKind::kBaseDrive) base_drives.push_back(n.name);
    if (n.kind == NodeKind::kFtSensor) ft_sensors.push_back(n.name);
  }
  for (int j = 1; j <= layout.arm_joints; ++j) {
    if (driven.count(j) == 0) {
      issues.push_back(
          {"nodes", "no drive for arm joint " + std::to_string(j),
           "one arm drive node (cia402_cst, mit, moteus or odrive) with joint = " + std::to_string(j)});
    }
  }
  if (base_drives.size() != 1) {
    std::string names;
    for (const std::string& b : base_drives) names += (names.empty() ? "" : ", ") + b;
    issues.push_back(
        {"nodes",
         std::to_string(base_drives.size()) + " base drives" + (names.empty() ? "" : " (" + names + ")"),
         "exactly one base_drive node"});
  }
  if (ft_sensors.size() > 1) {
    issues.push_back({"nodes." + ft_sensors[1], "a second F/T sensor (" + ft_sensors[0] + " is one)",
                      "at most one ft_sensor node"});
  }
  return issues;
}

}  // namespace tandem::drivers
