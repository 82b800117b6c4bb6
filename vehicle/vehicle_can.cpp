#include "vehicle/vehicle_can.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace tandem::vehicle {
namespace {

using drivers::NodeKind;
using schema::FieldSpec;
using schema::Type;
using schema::Values;

const std::vector<schema::FieldSpec> kBusFields{
    {.key = "interface",
     .type = Type::kString,
     .description = "SocketCAN interface (\"can0\") or simulated bus (\"sim:<name>\")"},
    {.key = "fd", .type = Type::kBool, .def = false, .description = "CAN FD bus (else classical)"},
    {.key = "bitrate",
     .type = Type::kInt,
     .unit = "bit/s",
     .def = std::int64_t{1'000'000},
     .min = 10'000,
     .max = 1'000'000,
     .description = "nominal (arbitration) bitrate"},
    {.key = "data_bitrate",
     .type = Type::kInt,
     .unit = "bit/s",
     .def = std::int64_t{0},
     .min = 0,
     .max = 8'000'000,
     .description = "FD data-phase bitrate (FD only, >= bitrate)"},
    {.key = "load_limit",
     .type = Type::kFloat,
     .def = 0.6,
     .min = 0.01,
     .max = 1.0,
     .description = "refuse to start above this worst-case load (fraction of the cycle)"},
    {.key = "sync_cob_id",
     .type = Type::kInt,
     .def = std::int64_t{0x80},
     .min = 1,
     .max = 0x7FF,
     .description = "COB-ID of the SYNC the controller sends every cycle"},
};
constexpr std::string_view kBusExtra[] = {"nodes"};

const std::vector<schema::FieldSpec> kPdoFields{
    {.key = "cob_id", .type = Type::kInt, .min = 1, .max = 0x7FF, .description = "COB-ID of the PDO"},
    {.key = "fd",
     .type = Type::kBool,
     .def = false,
     .description = "sent as a CAN FD frame with BRS (FD bus only)"},
};
constexpr std::string_view kPdoExtra[] = {"map"};

schema::FieldSpec type_field() {
  return {.key = "type",
          .type = Type::kEnum,
          .description = "node kind",
          .choices = {"cia402_cst", "base_drive", "ft_sensor", "mit", "moteus", "odrive"}};
}

/// Arm drives on a quasi-direct-drive protocol (docs/drives.md).
std::vector<schema::FieldSpec> qdd_fields(drivers::QddProtocol protocol) {
  using drivers::QddProtocol;
  const double id_min = protocol == QddProtocol::kOdrive ? 0 : 1;
  const double id_max = protocol == QddProtocol::kOdrive ? 63 : protocol == QddProtocol::kMoteus ? 126 : 127;
  std::vector<schema::FieldSpec> f{
      type_field(),
      {.key = "node_id",
       .type = Type::kInt,
       .min = id_min,
       .max = id_max,
       .description = "the drive's id: MIT CAN id, moteus servo id (id.id), ODrive node id"},
      {.key = "joint",
       .type = Type::kInt,
       .def = std::int64_t{0},
       .min = 0,
       .max = static_cast<double>(kMaxJoints - kBaseJoints),
       .description = "arm joint the drive moves (1..n); 0 = its node id"},
      {.key = "gear_ratio",
       .type = Type::kFloat,
       .def = 1.0,
       .min = 1e-3,
       .max = 1e4,
       .description = "actuator output turns per joint turn (a belt or gear after the actuator)"},
      {.key = "torque_limit_Nm",
       .type = Type::kFloat,
       .unit = "N m",
       .min = 1e-3,
       .max = 1e4,
       .description = "the actuator's output torque limit: commands are clamped to it; limits.tau_max of "
                      "the joint must not exceed it x gear_ratio"},
      {.key = "watchdog_ms",
       .type = Type::kInt,
       .unit = "ms",
       .def = std::int64_t{100},
       .min = 5,
       .max = 1000,
       .description = "the drive's own watchdog: no command for this long = torque off. moteus: sent in "
                      "every command (0x027); MIT (CAN_TIMEOUT) and ODrive (axis.config.watchdog_timeout): "
                      "flash it into the drive, tandem cannot set it over their protocols"},
  };
  f.push_back({.key = "brake",
               .type = Type::kBool,
               .def = false,
               .description =
                   "the joint has a holding brake that engages whenever the drive applies no torque "
                   "(wired to the drive's power stage, not commanded by tandem); without one the joint "
                   "is free when the torque is off (tandem-sim models both)"});
  if (protocol == QddProtocol::kMit || protocol == QddProtocol::kMoteus) {
    f.push_back({.key = "host_id",
                 .type = Type::kInt,
                 .def = std::int64_t{0},
                 .min = 0,
                 .max = 127,
                 .description = protocol == QddProtocol::kMit
                                    ? "CAN_MASTER: the id every MIT reply is sent on"
                                    : "source id of tandem's requests (the replies' destination)"});
  }
  if (protocol == QddProtocol::kMit) {
    const auto range = [&](const char* key, const char* unit, double def, const char* what) {
      f.push_back({.key = key,
                   .type = Type::kFloat,
                   .unit = unit,
                   .def = def,
                   .min = 1e-3,
                   .max = 1e4,
                   .description = what});
    };
    range("p_max_rad", "rad", 12.5, "MIT position range +-p_max (firmware P_MAX)");
    range("v_max_rad_s", "rad/s", 50.0, "MIT velocity range +-v_max (V_MAX)");
    range("kp_max", "N m/rad", 500.0, "MIT kp range 0..kp_max (KP_MAX)");
    range("kd_max", "N m s/rad", 5.0, "MIT kd range 0..kd_max (KD_MAX)");
    range("t_max_Nm", "N m", 18.0, "MIT torque range +-t_max (T_MAX)");
    f.push_back({.key = "reply_bytes",
                 .type = Type::kInt,
                 .def = std::int64_t{8},
                 .min = 6,
                 .max = 8,
                 .description = "the firmware's reply length (6 Katz mbed, 7 Katz 2023, 8 CubeMars with "
                                "temperature and error code): the bus-load proof and the simulated drive"});
    f.push_back({.key = "kd_Nms_rad",
                 .type = Type::kFloat,
                 .unit = "N m s/rad",
                 .def = 0.0,
                 .min = 0.0,
                 .max = 1e3,
                 .description = "joint damping run in the drive (kd of every command, v_des = 0); 0 = pure "
                                "torque"});
  }
  if (protocol == QddProtocol::kOdrive) {
    f.push_back({.key = "heartbeat_ms",
                 .type = Type::kInt,
                 .unit = "ms",
                 .def = std::int64_t{10},
                 .min = 1,
                 .max = 1000,
                 .description = "the drive's heartbeat_msg_rate_ms (flash it; encoder and torques at 1 ms)"});
    f.push_back({.key = "heartbeat_timeout_ms",
                 .type = Type::kInt,
                 .unit = "ms",
                 .def = std::int64_t{50},
                 .min = 0,
                 .max = 65535,
                 .description = "no heartbeat for this long = node fault; 0 = not watched"});
  }
  return f;
}

std::vector<schema::FieldSpec> drive_fields(bool arm) {
  std::vector<schema::FieldSpec> f{
      type_field(),
      {.key = "node_id", .type = Type::kInt, .min = 1, .max = 127, .description = "CANopen node id"},
      {.key = "heartbeat_ms",
       .type = Type::kInt,
       .unit = "ms",
       .def = std::int64_t{100},
       .min = 0,
       .max = 65535,
       .description = "producer heartbeat time set on the node (0x1017); 0 = none"},
      {.key = "heartbeat_timeout_ms",
       .type = Type::kInt,
       .unit = "ms",
       .def = std::int64_t{250},
       .min = 0,
       .max = 65535,
       .description = "heartbeat consumer time: no heartbeat for this long = node fault; 0 = not watched"},
      {.key = "sync_timeout_ms",
       .type = Type::kInt,
       .unit = "ms",
       .def = std::int64_t{200},
       .min = 0,
       .max = 65535,
       .description = "drive side: enabled and no SYNC for this long = the drive's abort-connection reaction "
                      "(0x6007, which tandem-rt sets to 1 = fault at start-up: torque off, brakes), so a "
                      "controller that dies leaves no torque; 0 = off (simulated drives; a real drive's "
                      "SYNC-loss time is its own setting)"},
  };
  if (arm) {
    f.push_back({.key = "joint",
                 .type = Type::kInt,
                 .def = std::int64_t{0},
                 .min = 0,
                 .max = static_cast<double>(kMaxJoints - kBaseJoints),
                 .description = "arm joint the drive moves (1..n = q1..qn, n = the vehicle's arm joints); "
                                "0 = its node id"});
    f.push_back({.key = "counts_per_rev",
                 .type = Type::kFloat,
                 .unit = "counts",
                 .def = 4096.0,
                 .min = 1,
                 .max = 1e9,
                 .description = "encoder counts per motor revolution"});
    f.push_back({.key = "gear_ratio",
                 .type = Type::kFloat,
                 .def = 1.0,
                 .min = 1e-3,
                 .max = 1e4,
                 .description = "motor revolutions per joint revolution"});
    f.push_back({.key = "torque_constant_Nm_A",
                 .type = Type::kFloat,
                 .unit = "N m/A",
                 .def = 0.1,
                 .min = 1e-6,
                 .max = 100,
                 .description = "motor torque constant"});
    f.push_back({.key = "rated_torque_Nm",
                 .type = Type::kFloat,
                 .unit = "N m",
                 .def = 1.0,
                 .min = 1e-6,
                 .max = 1e4,
                 .description = "motor rated torque (0x6076): 1000 per mille of 0x6071/0x6077"});
  }
  return f;
}
constexpr std::string_view kDriveExtra[] = {"rpdo", "tpdo"};

const std::vector<schema::FieldSpec> kFtFields{
    type_field(),
    {.key = "cob_id_a",
     .type = Type::kInt,
     .def = std::int64_t{0x1A0},
     .min = 1,
     .max = 0x7FF,
     .description = "frame A: Fx Fy Fz + sequence + status"},
    {.key = "cob_id_b",
     .type = Type::kInt,
     .def = std::int64_t{0x1A1},
     .min = 1,
     .max = 0x7FF,
     .description = "frame B: Tx Ty Tz + sequence + status"},
    {.key = "cob_id_command",
     .type = Type::kInt,
     .def = std::int64_t{0x1A2},
     .min = 1,
     .max = 0x7FF,
     .description = "tare command to the sensor"},
    {.key = "channel_bits",
     .type = Type::kInt,
     .def = std::int64_t{16},
     .min = 16,
     .max = 32,
     .description = "16 (classical frames) or 32 (14-byte FD frames)"},
    {.key = "counts_per_N",
     .type = Type::kFloat,
     .unit = "1/N",
     .def = 50.0,
     .min = 1e-6,
     .max = 1e9,
     .description = "force channel counts per newton"},
    {.key = "counts_per_Nm",
     .type = Type::kFloat,
     .unit = "1/(N m)",
     .def = 1000.0,
     .min = 1e-6,
     .max = 1e9,
     .description = "torque channel counts per newton metre"},
    {.key = "saturation_counts",
     .type = Type::kInt,
     .def = std::int64_t{32000},
     .min = 1,
     .max = 2147483647,
     .description = "absolute raw value at or above which a channel is saturated"},
    {.key = "stale_cycles",
     .type = Type::kInt,
     .def = std::int64_t{3},
     .min = 1,
     .max = 1000,
     .description = "cycles without a complete sample before it is stale"},
};

/// Where a field was written: in a vehicle file on a robot type, either file.
struct Source {
  std::string file;
  std::size_t line = 0;
};

// Sources of dotted field paths, so drivers::LayoutIssue fields map back to
// the file and line.
class Lines {
 public:
  explicit Lines(const schema::Context& ctx) : ctx_(ctx) {}
  void set(const std::string& field, const toml::node& n) {
    sources_[field] = {schema::file_of(n, ctx_), schema::line_of(n)};
  }
  [[nodiscard]] Source find(std::string field) const {
    for (;;) {
      if (auto it = sources_.find(field); it != sources_.end()) return it->second;
      const auto cut = field.find_last_of(".[ ");
      if (cut == std::string::npos) return {ctx_.file, 0};
      field.resize(cut);
    }
  }

 private:
  const schema::Context& ctx_;
  std::map<std::string, Source> sources_;
};

struct Parser {
  const std::string& file;
  schema::ConfigIssues& issues;
  schema::Context ctx{file, &issues};
  Lines lines{ctx};

  void add(const toml::node* n, const std::string& field, const std::string& reason,
           const std::string& allowed = {}) {
    issues.add(n != nullptr ? schema::file_of(*n, ctx) : file, n != nullptr ? schema::line_of(*n) : 0, field,
               reason, allowed);
  }

  bool parse_map(const toml::node* node, const std::string& field, drivers::PdoMapping& m) {
    const toml::array* arr = node != nullptr ? node->as_array() : nullptr;
    if (arr == nullptr) {
      add(node, field,
          node == nullptr ? "missing required field (array of object names)"
                          : "wrong type: expected an array of strings");
      return false;
    }
    std::string names;
    for (std::size_t i = 0; i < drivers::kPdoObjectCount; ++i) {
      names += (i ? ", " : "");
      names += drivers::info(static_cast<drivers::PdoObject>(i)).name;
    }
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& e = *arr->get(i);
      const std::string fe = field + "[" + std::to_string(i) + "]";
      lines.set(fe, e);
      const auto text = e.value<std::string>();
      if (!text) {
        add(&e, fe, "wrong type: expected a string \"object\" or \"object@byte\"");
        continue;
      }
      std::string name = *text;
      int offset = -1;
      if (const auto at = name.find('@'); at != std::string::npos) {
        const std::string off = name.substr(at + 1);
        name.resize(at);
        char* end = nullptr;
        const long v = std::strtol(off.c_str(), &end, 0);
        if (off.empty() || *end != '\0' || v < 0 || v > 63) {
          add(&e, fe, "bad byte offset '" + off + "'", "0..63");
          continue;
        }
        offset = static_cast<int>(v);
      }
      const auto obj = drivers::pdo_object_by_name(name);
      if (!obj) {
        add(&e, fe, "unknown object '" + name + "'", names);
        continue;
      }
      if (m.count >= drivers::kMaxPdoEntries) {
        add(&e, fe, "too many objects", "at most " + std::to_string(drivers::kMaxPdoEntries));
        break;
      }
      const std::uint8_t packed = m.length();
      m.entries[m.count] = {*obj, offset < 0 ? packed : static_cast<std::uint8_t>(offset)};
      ++m.count;
    }
    return true;
  }

  void parse_pdo(const toml::node* node, const std::string& field, drivers::PdoMapping& m) {
    const toml::table* t = node != nullptr ? node->as_table() : nullptr;
    if (t == nullptr) {
      add(node, field, "wrong type: expected an inline table { cob_id = ..., map = [...] }");
      return;
    }
    lines.set(field, *node);
    Values v;
    schema::check_table(t, field, kPdoFields, ctx, v, kPdoExtra);
    m = drivers::PdoMapping{};
    m.cob_id = static_cast<std::uint32_t>(v.integer(field + ".cob_id"));
    m.fd = v.boolean(field + ".fd");
    if (const toml::node* c = t->get("cob_id")) lines.set(field + ".cob_id", *c);
    if (const toml::node* f = t->get("fd")) lines.set(field + ".fd", *f);
    lines.set(field + ".map", t->get("map") != nullptr ? *t->get("map") : *node);
    (void)parse_map(t->get("map"), field + ".map", m);
  }

  drivers::NodeConfig parse_node(const std::string& name, const toml::node& node) {
    drivers::NodeConfig n;
    n.name = name;
    const std::string p = "nodes." + name;
    lines.set(p, node);
    const toml::table* t = node.as_table();
    if (t == nullptr) {
      add(&node, p, "wrong type: expected a table [" + p + "]");
      return n;
    }
    const std::string type =
        t->get("type") != nullptr ? t->get("type")->value_or(std::string{}) : std::string{};
    n.kind = type == "base_drive"                                      ? NodeKind::kBaseDrive
             : type == "ft_sensor"                                     ? NodeKind::kFtSensor
             : (type == "mit" || type == "moteus" || type == "odrive") ? NodeKind::kQdd
                                                                       : NodeKind::kCia402Cst;
    for (auto&& [k, val] : *t) lines.set(p + "." + std::string(k.str()), val);
    Values v;
    if (n.kind == NodeKind::kQdd) {
      using drivers::QddProtocol;
      const QddProtocol proto = type == "mit"      ? QddProtocol::kMit
                                : type == "moteus" ? QddProtocol::kMoteus
                                                   : QddProtocol::kOdrive;
      static const std::vector<schema::FieldSpec> kMit = qdd_fields(QddProtocol::kMit);
      static const std::vector<schema::FieldSpec> kMoteus = qdd_fields(QddProtocol::kMoteus);
      static const std::vector<schema::FieldSpec> kOdrive = qdd_fields(QddProtocol::kOdrive);
      schema::check_table(t, p,
                          proto == QddProtocol::kMit      ? kMit
                          : proto == QddProtocol::kMoteus ? kMoteus
                                                          : kOdrive,
                          ctx, v);
      drivers::QddConfig& q = n.qdd;
      q.protocol = proto;
      q.id = static_cast<std::uint8_t>(v.integer(p + ".node_id"));
      n.node_id = q.id;
      const auto joint = v.integer(p + ".joint");
      n.joint = static_cast<int>(joint != 0 ? joint : static_cast<std::int64_t>(q.id));
      q.gear_ratio = v.real(p + ".gear_ratio");
      q.torque_limit_Nm = v.real(p + ".torque_limit_Nm");
      q.watchdog_s = static_cast<double>(v.integer(p + ".watchdog_ms")) * 1e-3;
      q.brake = v.boolean(p + ".brake");
      if (proto != QddProtocol::kOdrive) q.host_id = static_cast<std::uint8_t>(v.integer(p + ".host_id"));
      if (proto == QddProtocol::kMit) {
        q.mit = {v.real(p + ".p_max_rad"), v.real(p + ".v_max_rad_s"), v.real(p + ".kp_max"),
                 v.real(p + ".kd_max"), v.real(p + ".t_max_Nm")};
        q.mit_reply_len = static_cast<std::uint8_t>(v.integer(p + ".reply_bytes"));
        q.mit_kd_Nms_rad = v.real(p + ".kd_Nms_rad");
      }
      if (proto == QddProtocol::kOdrive) {
        q.heartbeat_ms = static_cast<std::uint32_t>(v.integer(p + ".heartbeat_ms"));
        q.heartbeat_timeout_ns = v.integer(p + ".heartbeat_timeout_ms") * 1'000'000;
      }
      return n;
    }
    if (n.kind == NodeKind::kFtSensor) {
      schema::check_table(t, p, kFtFields, ctx, v);
      n.ft.cob_id_a = static_cast<std::uint32_t>(v.integer(p + ".cob_id_a"));
      n.ft.cob_id_b = static_cast<std::uint32_t>(v.integer(p + ".cob_id_b"));
      n.ft.cob_id_command = static_cast<std::uint32_t>(v.integer(p + ".cob_id_command"));
      n.ft.channel_bytes = static_cast<std::uint8_t>(v.integer(p + ".channel_bits") / 8);
      n.ft.counts_per_N = v.real(p + ".counts_per_N");
      n.ft.counts_per_Nm = v.real(p + ".counts_per_Nm");
      n.ft.saturation_counts = static_cast<std::int32_t>(v.integer(p + ".saturation_counts"));
      n.ft.stale_cycles = static_cast<std::uint32_t>(v.integer(p + ".stale_cycles"));
      return n;
    }
    const bool arm = n.kind == NodeKind::kCia402Cst;
    static const std::vector<schema::FieldSpec> kArm = drive_fields(true);
    static const std::vector<schema::FieldSpec> kBase = drive_fields(false);
    schema::check_table(t, p, arm ? kArm : kBase, ctx, v, kDriveExtra);
    n.node_id = static_cast<std::uint8_t>(v.integer(p + ".node_id"));
    n.heartbeat_period_ms = static_cast<std::uint32_t>(v.integer(p + ".heartbeat_ms"));
    n.pdo = arm ? drivers::default_cst_drive_config(n.node_id, false)
                : drivers::default_base_drive_config(n.node_id);
    n.pdo.heartbeat_timeout_ns = v.integer(p + ".heartbeat_timeout_ms") * 1'000'000;
    n.pdo.sync_timeout_ns = v.integer(p + ".sync_timeout_ms") * 1'000'000;
    if (arm) {
      const auto joint = v.integer(p + ".joint");
      n.joint = static_cast<int>(joint != 0 ? joint : static_cast<std::int64_t>(n.node_id));
      n.scaling.counts_per_rev = v.real(p + ".counts_per_rev");
      n.scaling.gear_ratio = v.real(p + ".gear_ratio");
      n.scaling.torque_constant_Nm_A = v.real(p + ".torque_constant_Nm_A");
      n.scaling.rated_torque_Nm = v.real(p + ".rated_torque_Nm");
    }
    if (const toml::node* r = t->get("rpdo")) parse_pdo(r, p + ".rpdo", n.pdo.rpdo);
    if (const toml::node* tp = t->get("tpdo")) {
      const toml::array* arr = tp->as_array();
      if (arr == nullptr || arr->empty() || arr->size() > drivers::kMaxTpdos) {
        add(tp, p + ".tpdo",
            "expected an array of 1.." + std::to_string(drivers::kMaxTpdos) + " inline tables");
      } else {
        n.pdo.tpdo_count = static_cast<std::uint8_t>(arr->size());
        for (std::size_t i = 0; i < arr->size(); ++i) {
          parse_pdo(arr->get(i), p + ".tpdo[" + std::to_string(i) + "]", n.pdo.tpdo[i]);
        }
      }
    }
    return n;
  }

  drivers::BusConfig parse_bus(const std::string& name, const toml::node& node) {
    drivers::BusConfig b;
    b.name = name;
    const std::string p = "buses." + name;
    lines.set(p, node);
    const toml::table* t = node.as_table();
    if (t == nullptr) {
      add(&node, p, "wrong type: expected a table [" + p + "]");
      return b;
    }
    for (auto&& [k, val] : *t) lines.set(p + "." + std::string(k.str()), val);
    Values v;
    schema::check_table(t, p, kBusFields, ctx, v, kBusExtra);
    b.interface = v.text(p + ".interface");
    b.fd = v.boolean(p + ".fd");
    b.bitrate_bps = static_cast<std::uint32_t>(v.integer(p + ".bitrate"));
    b.data_bitrate_bps = static_cast<std::uint32_t>(v.integer(p + ".data_bitrate"));
    b.load_limit = v.real(p + ".load_limit");
    b.sync_cob_id = static_cast<std::uint32_t>(v.integer(p + ".sync_cob_id"));
    const toml::node* nodes = t->get("nodes");
    const toml::array* arr = nodes != nullptr ? nodes->as_array() : nullptr;
    if (arr == nullptr) {
      add(nodes != nullptr ? nodes : &node, p + ".nodes",
          nodes == nullptr ? "missing required field (array of node names)"
                           : "wrong type: expected an array of node names");
      return b;
    }
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& e = *arr->get(i);
      lines.set(p + ".nodes[" + std::to_string(i) + "]", e);
      if (auto s = e.value<std::string>()) {
        b.nodes.push_back(*s);
      } else {
        add(&e, p + ".nodes[" + std::to_string(i) + "]", "wrong type: expected a node name (string)");
      }
    }
    return b;
  }
};

const toml::table* section(const toml::table& doc, std::string_view name, Parser& ps) {
  const toml::node* n = doc.get(name);
  if (n == nullptr) {
    // Built by appending: `"literal" + std::string(...)` trips GCC 12's false
    // -Wrestrict at -O3 (GCC bug 105329).
    const std::string n_str(name);
    std::string reason = "missing section [";
    reason.append(n_str).append("]");
    std::string allowed = "[";
    allowed.append(n_str).append(".<name>] tables");
    ps.issues.add(ps.file, 0, n_str, reason, allowed);
    return nullptr;
  }
  if (const toml::table* t = n->as_table()) return t;
  ps.add(n, std::string(name), "wrong type: expected a table");
  return nullptr;
}

/// A QDD drive must carry its joint's range, speed and torque (limits.*)
/// within its protocol's value ranges: an MIT position beyond +-p_max wraps,
/// and a torque beyond the drive's limit is clamped where the controller
/// does not see it.
std::vector<drivers::LayoutIssue> check_qdd_against_limits(const drivers::BusLayout& layout,
                                                           const VehicleConfig& vehicle) {
  std::vector<drivers::LayoutIssue> out;
  char buf[256];
  for (const drivers::NodeConfig& n : layout.nodes) {
    if (n.kind != NodeKind::kQdd || n.joint < 1) continue;
    const std::size_t j = drivers::q_index_of_arm_joint(n.joint);
    if (j >= vehicle.n_joints) continue;  // validate_layout reported the joint
    const drivers::QddConfig& q = n.qdd;
    const std::string p = "nodes." + n.name;
    const double tau_max = vehicle.limits.tau_max[j];
    if (tau_max > q.torque_limit_Nm * q.gear_ratio * (1.0 + 1e-9)) {
      std::snprintf(buf, sizeof buf,
                    "limits.tau_max of joint %d is %.4g N m, above torque_limit_Nm x gear_ratio = %.4g N m",
                    n.joint, tau_max, q.torque_limit_Nm * q.gear_ratio);
      out.push_back({p + ".torque_limit_Nm", buf, ">= tau_max / gear_ratio"});
    }
    if (q.protocol != drivers::QddProtocol::kMit) continue;
    const double reach =
        std::max(std::abs(vehicle.limits.q_min[j]), std::abs(vehicle.limits.q_max[j])) * q.gear_ratio;
    if (reach > q.mit.p_max_rad) {
      std::snprintf(buf, sizeof buf,
                    "joint %d's range needs +-%.4g rad at the actuator (limits x gear_ratio); MIT positions "
                    "wrap beyond +-%.4g",
                    n.joint, reach, q.mit.p_max_rad);
      out.push_back({p + ".p_max_rad", buf, ">= the joint's range x gear_ratio"});
    }
    const double speed = vehicle.limits.dq_max[j] * q.gear_ratio;
    if (speed > q.mit.v_max_rad_s) {
      std::snprintf(buf, sizeof buf,
                    "joint %d's dq_max needs +-%.4g rad/s at the actuator, above v_max_rad_s %.4g", n.joint,
                    speed, q.mit.v_max_rad_s);
      out.push_back({p + ".v_max_rad_s", buf, ">= dq_max x gear_ratio"});
    }
  }
  return out;
}

}  // namespace

drivers::BusLayout parse_vehicle_can(const toml::table& doc, const std::string& file, double cycle_hz,
                                     int arm_joints) {
  schema::ConfigIssues issues;
  Parser ps{file, issues};
  drivers::BusLayout layout;
  layout.cycle_hz = cycle_hz;
  layout.arm_joints = arm_joints;
  if (const toml::table* nodes = section(doc, "nodes", ps)) {
    for (auto&& [k, v] : *nodes) layout.nodes.push_back(ps.parse_node(std::string(k.str()), v));
  }
  if (const toml::table* buses = section(doc, "buses", ps)) {
    for (auto&& [k, v] : *buses) layout.buses.push_back(ps.parse_bus(std::string(k.str()), v));
  }
  // Field-level problems first: a layout built from defaults would only add noise.
  issues.throw_if_any();
  for (const drivers::LayoutIssue& i : drivers::validate_layout(layout)) {
    const Source at = ps.lines.find(i.field);
    issues.add(at.file, at.line, i.field, i.reason, i.allowed);
  }
  issues.throw_if_any();
  return layout;
}

drivers::BusLayout load_vehicle_can(const VehicleConfig& vehicle) {
  if (!vehicle.doc) throw schema::ConfigError(vehicle.file + ": no parsed document");
  drivers::BusLayout layout =
      parse_vehicle_can(*vehicle.doc, vehicle.file, 1e9 / static_cast<double>(vehicle.rt.period_ns),
                        static_cast<int>(vehicle.n_joints - kBaseJoints));
  schema::ConfigIssues issues;
  const schema::Context ctx{vehicle.file, &issues};
  const auto add = [&](const drivers::LayoutIssue& i) {
    const toml::node* at = vehicle.doc->at_path(i.field).node();
    issues.add(at != nullptr ? schema::file_of(*at, ctx) : vehicle.file,
               at != nullptr ? schema::line_of(*at) : 0, i.field, i.reason, i.allowed);
  };
  for (const drivers::LayoutIssue& i : drivers::validate_drive_set(layout)) add(i);
  for (const drivers::LayoutIssue& i : check_qdd_against_limits(layout, vehicle)) add(i);
  issues.throw_if_any();
  return layout;
}

void require_bus_load_within_limits(const drivers::BusLayout& layout, const std::string& file) {
  const auto loads = drivers::compute_bus_load(layout);
  if (drivers::all_within_limits(loads)) return;
  std::string msg = file + ": buses: worst-case bus load above the limit, refusing to start\n";
  msg += drivers::format_load_table(loads);
  throw schema::ConfigError(msg);
}

namespace vehicle_can_schema {
std::string markdown() {
  std::string s = "Buses:\n\n";
  s += schema::markdown_table("buses.<name>", kBusFields);
  s += "\n`buses.<name>.nodes`: array of node names (each node on exactly one bus).\n\n";
  s += "Arm drives (`type = \"cia402_cst\"`):\n\n";
  s += schema::markdown_table("nodes.<name>", drive_fields(true));
  s += "\nBase drive (`type = \"base_drive\"`):\n\n";
  s += schema::markdown_table("nodes.<name>", drive_fields(false));
  s += "\nArm drives on MIT mode (`type = \"mit\"`, docs/drives.md):\n\n";
  s += schema::markdown_table("nodes.<name>", qdd_fields(drivers::QddProtocol::kMit));
  s += "\nArm drives on moteus (`type = \"moteus\"`, CAN FD buses only):\n\n";
  s += schema::markdown_table("nodes.<name>", qdd_fields(drivers::QddProtocol::kMoteus));
  s += "\nArm drives on ODrive CANSimple, firmware 0.6 (`type = \"odrive\"`):\n\n";
  s += schema::markdown_table("nodes.<name>", qdd_fields(drivers::QddProtocol::kOdrive));
  s += "\nF/T sensor (`type = \"ft_sensor\"`):\n\n";
  s += schema::markdown_table("nodes.<name>", kFtFields);
  s += "\nPDOs of the drives (`rpdo = {...}`, `tpdo = [{...}, ...]`, up to 4 TPDOs):\n\n";
  s += schema::markdown_table("nodes.<name>.rpdo", kPdoFields);
  s += "\n`map`: array of object names, or \"name@byte\" for an explicit byte offset.\n";
  return s;
}
}  // namespace vehicle_can_schema

void set_instance_name(VehicleConfig& vehicle, drivers::BusLayout& layout, const std::string& name) {
  const std::string old_prefix = "sim:" + vehicle.name + "_";
  set_instance_name(vehicle, name);
  for (drivers::BusConfig& b : layout.buses) {
    if (b.interface.rfind(old_prefix, 0) == 0)
      b.interface = "sim:" + name + "_" + b.interface.substr(old_prefix.size());
  }
}

}  // namespace tandem::vehicle
