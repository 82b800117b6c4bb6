// [buses]/[nodes] of the vehicle file: the shipped vehicles pass, and each
// kind of mistake gives one precise `file:line: field: reason` message.
#include "vehicle/vehicle_can.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/apps/vehicle_test_util.hpp"

namespace tandem {
namespace {

// Line numbers below refer to this text (line 1 = "[buses.arm]").
constexpr const char* kGood = R"([buses.arm]
interface = "sim:t_arm"
fd = true
bitrate = 1000000
data_bitrate = 5000000
nodes = ["j1", "j2"]

[nodes.j1]
type = "cia402_cst"
node_id = 1
gear_ratio = 50.0
rpdo = { cob_id = 0x201, fd = true, map = ["controlword", "target_torque"] }
tpdo = [{ cob_id = 0x181, fd = true, map = ["statusword", "position_actual", "velocity_actual"] }]

[nodes.j2]
type = "cia402_cst"
node_id = 2
tpdo = [{ cob_id = 0x182, map = ["statusword", "position_actual"] }, { cob_id = 0x282, map = ["velocity_actual"] }]
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

drivers::BusLayout parse(const std::string& text) {
  const toml::table doc = toml::parse(std::string_view(text), std::string_view("t.toml"));
  return vehicle::parse_vehicle_can(doc, "t.toml", 1000.0, 6);
}

std::string error_of(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const schema::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no schema::ConfigError for:\n" << text;
  return {};
}

TEST(VehicleCan, GoodLayoutParses) {
  const drivers::BusLayout l = parse(kGood);
  ASSERT_EQ(l.buses.size(), 1U);
  EXPECT_TRUE(l.buses[0].fd);
  EXPECT_EQ(l.buses[0].data_bitrate_bps, 5'000'000U);
  ASSERT_EQ(l.nodes.size(), 2U);
  const drivers::NodeConfig& j1 = *l.node("j1");
  EXPECT_EQ(j1.pdo.rpdo.cob_id, 0x201U);
  EXPECT_TRUE(j1.pdo.rpdo.fd);
  ASSERT_EQ(j1.pdo.tpdo_count, 1);
  EXPECT_EQ(j1.pdo.tpdo[0].length(), 10);
  EXPECT_DOUBLE_EQ(j1.scaling.gear_ratio, 50.0);
  EXPECT_EQ(j1.pdo.heartbeat_timeout_ns, 250'000'000) << "schema default";
  EXPECT_EQ(l.node("j2")->pdo.tpdo_count, 2);
  EXPECT_EQ(l.node("j2")->pdo.rpdo.cob_id, 0x202U) << "default RPDO1 of node 2";
}

TEST(VehicleCan, UnknownNode) {
  const std::string e = error_of(replace(kGood, R"(nodes = ["j1", "j2"])", R"(nodes = ["j1", "j2", "j9"])"));
  EXPECT_NE(e.find("t.toml:6: buses.arm.nodes[2]: unknown node 'j9' (allowed: a name defined under [nodes])"),
            std::string::npos)
      << e;
}

TEST(VehicleCan, DuplicateCobId) {
  const std::string e = error_of(replace(kGood, "cob_id = 0x182", "cob_id = 0x181"));
  EXPECT_NE(e.find("t.toml:18: nodes.j2.tpdo[0].cob_id: duplicate COB-ID 0x181 on bus arm (also "
                   "nodes.j1.tpdo[0].cob_id)"),
            std::string::npos)
      << e;
}

TEST(VehicleCan, OverlappingMapping) {
  const std::string e = error_of(replace(kGood, R"("statusword", "position_actual", "velocity_actual"])",
                                         R"("statusword", "position_actual@1", "velocity_actual"])"));
  EXPECT_NE(
      e.find("t.toml:13: nodes.j1.tpdo[0].map[1]: overlapping mapping: position_actual (bytes 1..4) overlaps "
             "statusword (bytes 0..1)"),
      std::string::npos)
      << e;
}

TEST(VehicleCan, BitrateOutOfRange) {
  std::string e = error_of(replace(kGood, "bitrate = 1000000", "bitrate = 2000000"));
  EXPECT_NE(e.find("t.toml:4: buses.arm.bitrate: out of range: 2000000 (allowed: 10000..1e+06)"),
            std::string::npos)
      << e;
  e = error_of(replace(kGood, "data_bitrate = 5000000", "data_bitrate = 500000"));
  EXPECT_NE(e.find("t.toml:5: buses.arm.data_bitrate: data bitrate out of range: 500000"), std::string::npos)
      << e;
}

TEST(VehicleCan, FieldMistakesAreAllReported) {
  std::string t = replace(kGood, R"(type = "cia402_cst"
node_id = 2)",
                          R"(type = "cia402_cst"
node_id = 200
gear = 3)");
  t = replace(t, R"(map = ["controlword", "target_torque"])", R"(map = ["controlword", "torque"])");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("t.toml:17: nodes.j2.node_id: out of range: 200 (allowed: 1..127)"), std::string::npos)
      << e;
  EXPECT_NE(e.find("t.toml:18: nodes.j2.gear: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("t.toml:12: nodes.j1.rpdo.map[1]: unknown object 'torque'"), std::string::npos) << e;
}

TEST(VehicleCan, FdPdoOnClassicalBus) {
  const std::string e = error_of(replace(kGood, "fd = true\nbitrate", "fd = false\nbitrate"));
  EXPECT_NE(e.find("buses.arm.data_bitrate: set on a classical bus"), std::string::npos) << e;
}

TEST(VehicleCan, ShippedVehiclesPassTheLoadCheck) {
  for (const char* f : {"config/vehicles/romeo.toml", "config/vehicles/juliet.toml"}) {
    const vehicle::VehicleConfig v = vehicle::load_vehicle(f);
    const drivers::BusLayout l = vehicle::load_vehicle_can(v);
    EXPECT_EQ(l.buses.size(), 3U) << f;
    EXPECT_EQ(l.nodes.size(), 8U) << f;
    EXPECT_NO_THROW(vehicle::require_bus_load_within_limits(l, f)) << f;
  }
}

TEST(VehicleCan, VehicleWithoutAllDrivesIsRefusedAtLoad) {
  // romeo without arm drive j4: a consistent bus layout, but not the vehicle.
  // Written out in full, so that the drive and its bus are in one text.
  std::string t = testing::flat_vehicle_text("romeo");
  const std::size_t from = t.find("[nodes.j4]\n"), to = t.find("[nodes.j5]\n");
  ASSERT_TRUE(from != std::string::npos && to != std::string::npos && from < to);
  t.erase(from, to - from);
  const std::string list = R"(nodes = ["j4", "j5", "j6", "wrist_ft"])";
  const std::size_t at = t.find(list);
  ASSERT_NE(at, std::string::npos);
  t.replace(at, list.size(), R"(nodes = ["j5", "j6", "wrist_ft"])");
  // The error names the line where the nodes tables begin (counted, so the
  // test does not break when the file above them grows).
  const std::size_t nodes_at = t.find("[nodes.");
  ASSERT_NE(nodes_at, std::string::npos);
  const auto nodes_line = 1 + std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(nodes_at), '\n');
  const std::string urdf = R"("../robots/xr4000_puma560.urdf")";
  const std::size_t u = t.find(urdf);
  ASSERT_NE(u, std::string::npos);
  t.replace(u, urdf.size(),
            "\"" + std::filesystem::absolute("config/robots/xr4000_puma560.urdf").string() + "\"");
  const std::string path = ::testing::TempDir() + "drive_set_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(path) << t;
  try {
    (void)vehicle::load_vehicle_can(vehicle::load_vehicle(path));
    ADD_FAILURE() << "a vehicle without a drive for joint 4 was accepted";
  } catch (const schema::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(nodes_line) +
                                         ": nodes: no drive for arm joint 4 (allowed: one arm drive node "
                                         "(cia402_cst, mit, moteus or odrive) with joint = 4)"),
              std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
}

TEST(VehicleCan, InstanceNameRenamesTheVehiclesSimulatedBusesOnly) {
  vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/romeo.toml");
  drivers::BusLayout l = vehicle::load_vehicle_can(v);
  ASSERT_EQ(l.buses.size(), 3U);
  l.buses[2].interface = "can2";  // a real interface is left alone
  vehicle::set_instance_name(v, l, "romeo_run7");
  EXPECT_EQ(v.name, "romeo_run7");
  EXPECT_EQ(l.buses[0].interface, "sim:romeo_run7_arm_a");
  EXPECT_EQ(l.buses[1].interface, "sim:romeo_run7_arm_b");
  EXPECT_EQ(l.buses[2].interface, "can2");
  try {
    vehicle::set_instance_name(v, l, "Romeo-2");
    ADD_FAILURE() << "an invalid name was accepted";
  } catch (const schema::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--name: invalid vehicle name \"Romeo-2\" (allowed: [a-z0-9_]+"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(v.name, "romeo_run7");  // unchanged by the refused name
  EXPECT_EQ(l.buses[0].interface, "sim:romeo_run7_arm_a");
}

TEST(VehicleCan, OverloadedVehicleIsRefusedWithTable) {
  const vehicle::VehicleConfig v = vehicle::load_vehicle("tests/apps/vehicle_can_overloaded.toml");
  const drivers::BusLayout l = vehicle::load_vehicle_can(v);
  try {
    vehicle::require_bus_load_within_limits(l, v.file);
    FAIL() << "overloaded layout accepted";
  } catch (const schema::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("worst-case bus load above the limit, refusing to start"), std::string::npos) << m;
    EXPECT_NE(m.find("bus all:"), std::string::npos) << m;
    EXPECT_NE(m.find("wrist_ft"), std::string::npos) << m;
    EXPECT_NE(m.find("266.0%  limit 60%: OVERLOADED"), std::string::npos) << m;
  }
}

TEST(VehicleCan, QddExamplesLoadAndPassTheirProof) {
  for (const char* v : {"tybalt", "paris", "balthasar"}) {
    const drivers::BusLayout l =
        vehicle::load_vehicle_can(vehicle::load_vehicle(std::string("config/vehicles/") + v + ".toml"));
    EXPECT_TRUE(drivers::all_within_limits(drivers::compute_bus_load(l))) << v;
  }
}

TEST(VehicleCan, QddNodesAreCheckedAgainstTheirBusAndTheJointLimits) {
  // toml++ refuses a table defined twice: each case edits a key in place.
  const auto with = [](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = testing::read_text("config/vehicles/" + name + ".toml");
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const testing::VehicleDir dir;  // laid out like config/: the robot type beside
    dir.write_robot_type("xr4000_puma560.toml", testing::read_text("config/robot_types/xr4000_puma560.toml"));
    std::string what;
    try {
      (void)vehicle::load_vehicle_can(vehicle::load_vehicle(dir.write(name + ".toml", text)));
    } catch (const schema::ConfigError& e) {
      what = e.what();
    }
    return what;
  };
  // MIT positions wrap beyond +-p_max: j6's +-4.64 rad x 2 needs 9.28.
  std::string e = with("tybalt",
                       "node_id = 6\ngear_ratio = 2.0\ntorque_limit_Nm = 18.0\nwatchdog_ms = 100           # "
                       "flash CAN_TIMEOUT = 4000 loop cycles (40 kHz) into the drive\np_max_rad = 12.5",
                       "node_id = 6\ngear_ratio = 2.0\ntorque_limit_Nm = 18.0\np_max_rad = 9.0");
  EXPECT_NE(e.find("nodes.j6.p_max_rad: joint 6's range needs +-9.285 rad"), std::string::npos) << e;
  // A torque limit below the joint's tau_max / gear.
  e = with("paris", "gear_ratio = 12.0", "gear_ratio = 10.0");
  EXPECT_NE(e.find("nodes.j2.torque_limit_Nm: limits.tau_max of joint 2 is 186.4 N m"), std::string::npos)
      << e;
  // moteus needs an FD bus.
  e = with(
      "paris",
      "[buses.arm_c]\ninterface = \"sim:paris_arm_c\"\nfd = true\nbitrate = 1000000\ndata_bitrate = 5000000",
      "[buses.arm_c]\ninterface = \"sim:paris_arm_c\"\nfd = false\nbitrate = 1000000\ndata_bitrate = 0");
  EXPECT_NE(e.find("nodes.j5.type: moteus frames are CAN FD"), std::string::npos) << e;
  // ODrive node 4's command 0x00 is the SYNC 0x080.
  e = with("balthasar", "node_id = 3\ngear_ratio = 9.0", "node_id = 4\njoint = 3\ngear_ratio = 9.0");
  EXPECT_NE(e.find("duplicate COB-ID 0x080"), std::string::npos) << e;
  // Two MIT drives with one id on a bus; an MIT id equal to the replies' host id.
  e = with("tybalt", "node_id = 2\n", "node_id = 1\njoint = 2\n");
  EXPECT_NE(e.find("duplicate mit id 1 on bus arm_a"), std::string::npos) << e;
  e = with("tybalt", "node_id = 1\n", "node_id = 1\nhost_id = 1\n");
  EXPECT_NE(e.find("nodes.j1.node_id: equals host_id 1"), std::string::npos) << e;
  // An ODrive's heartbeat confirms its disable: too slow for the safe stop,
  // or a consumer that would fire between two heartbeats.
  e = with("balthasar", "heartbeat_ms = 10 ", "heartbeat_ms = 60 ");
  EXPECT_NE(e.find("nodes.j3.heartbeat_ms: too slow: 60 ms"), std::string::npos) << e;
  e = with("balthasar", "heartbeat_timeout_ms = 50", "heartbeat_timeout_ms = 15");
  EXPECT_NE(e.find("nodes.j3.heartbeat_timeout_ms: 15 ms is less than two heartbeats"), std::string::npos)
      << e;
  // A classical-only controller beside FD frames: the ODrive on romeo's FD arm_b.
  e = with("balthasar", "interface = \"sim:balthasar_arm_b\"\n",
           "interface = \"sim:balthasar_arm_b\"\nnodes = [\"j3\", \"j4\", \"j5\", \"j6\", \"wrist_ft\"]\n");
  EXPECT_NE(e.find("nodes.j3.type: odrive drives are classical CAN; j4 sends CAN FD frames on bus arm_b"),
            std::string::npos)
      << e;
  // An 11-bit id whose low byte is a moteus servo's id is addressed to it.
  e = with("paris", "[nodes.j5]", "[nodes.wrist_ft]\ncob_id_command = 0x105\n\n[nodes.j5]");
  EXPECT_NE(e.find("0x105 is addressed to moteus servo 5 (j5) on bus arm_c"), std::string::npos) << e;
  // A CiA 402 key on a QDD node is refused with the node's own keys.
  e = with("tybalt", "node_id = 1\n", "node_id = 1\ncounts_per_rev = 4096\n");
  EXPECT_NE(e.find("nodes.j1.counts_per_rev: unknown key"), std::string::npos) << e;
}

TEST(VehicleCan, DocsListEveryField) {
  std::ifstream in("docs/can.md");
  ASSERT_TRUE(in.good());
  std::stringstream doc;
  doc << in.rdbuf();
  EXPECT_NE(doc.str().find(vehicle::vehicle_can_schema::markdown()), std::string::npos)
      << "docs/can.md \"Field reference\" is out of date; regenerate it from "
         "vehicle_can_schema::markdown():\n"
      << vehicle::vehicle_can_schema::markdown();
}

}  // namespace
}  // namespace tandem
