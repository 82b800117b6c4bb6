// A vehicle file read on top of its robot-type file (docs/vehicle-file.md
// "Robot types"): the merge rule, the URDF resolved from the file that names
// it, and every message naming the file and line that hold the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/apps/vehicle_test_util.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem {
namespace {

using testing::VehicleDir;

// The shipped pair, written into a VehicleDir laid out like config/.
const std::string kType = testing::read_text("config/robot_types/xr4000_puma560.toml");
const std::string kRomeo = testing::read_text("config/vehicles/romeo.toml");
constexpr const char* kTypeFile = "xr4000_puma560.toml";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: \"" << from << "\" not in the text";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// ":<line>" of the first line of `text` starting with `prefix`, after the
/// line starting with `after` if given.
std::string at_line(const std::string& text, const std::string& prefix, const std::string& after = {}) {
  std::size_t line = 1;
  bool past = after.empty();
  for (std::size_t pos = 0; pos < text.size(); ++line) {
    if (!past) {
      past = text.compare(pos, after.size(), after) == 0;
    } else if (text.compare(pos, prefix.size(), prefix) == 0) {
      return ":" + std::to_string(line);
    }
    pos = text.find('\n', pos);
    if (pos == std::string::npos) break;
    ++pos;
  }
  ADD_FAILURE() << "no line starts with " << prefix;
  return ":?";
}

struct Files {
  std::string vehicle;
  std::string type;
};

Files write(const VehicleDir& dir, const std::string& vehicle_text, const std::string& type_text) {
  return {dir.write("v.toml", vehicle_text), dir.write_robot_type(kTypeFile, type_text)};
}

/// what() of the ConfigError from loading the vehicle and then its buses, or "".
std::string load_error(const std::string& vehicle_path) {
  try {
    (void)vehicle::load_vehicle_can(vehicle::load_vehicle(vehicle_path));
  } catch (const schema::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotType, VehicleOverridesTheTypeKeyByKey) {
  const VehicleDir dir;
  // [rt] in both files; [lcm] only in the type file; arrays replaced whole.
  const std::string type = replace(kType, "telemetry_decimation = 1", "telemetry_decimation = 7");
  const std::string vehicle = replace(kRomeo, "priority = 80", "priority = 70") +
                              "nodes = [\"wrist_ft\", \"j4\"]\n\n[limits]\nsafe_state = \"joint_damping\"\n";
  const vehicle::VehicleConfig c = vehicle::load_vehicle(write(dir, vehicle, type).vehicle);
  EXPECT_EQ(c.rt.priority, 70) << "the vehicle's key wins";
  EXPECT_EQ(c.rt.core, 1);
  EXPECT_EQ(c.rt.feedback_timeout_ms, 50) << "the type's other keys of the same table stay";
  EXPECT_EQ(c.rt.period_ns, 1'000'000);
  EXPECT_EQ(c.limits.safe_state, vehicle::SafeState::kJointDamping);
  EXPECT_EQ(c.limits.q_min.size(), 9u);
  EXPECT_EQ(c.lcm.telemetry_decimation, 7) << "a table only in the type file is kept";
  EXPECT_EQ(c.lcm.url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(c.name, "romeo");
  EXPECT_EQ(c.n_joints, 9u);
  const toml::array* nodes = c.doc->at_path("buses.base.nodes").as_array();
  ASSERT_NE(nodes, nullptr);
  EXPECT_EQ(nodes->size(), 2u) << "an array is replaced whole, not merged element by element";
  EXPECT_EQ(c.doc->at_path("buses.base.interface").value_or(std::string{}), "sim:romeo_base");
  EXPECT_EQ(c.doc->at_path("buses.base.bitrate").value_or(0), 1'000'000);
}

TEST(RobotType, ANodeOfAnotherTypeReplacesTheTypesNodeWhole) {
  const VehicleDir dir;
  // j3 refitted with an ODrive: none of the type's CiA 402 keys (counts_per_rev,
  // rpdo, tpdo, ...) may reach the ODrive node, which would refuse them.
  const std::string vehicle =
      replace(kRomeo, "interface = \"sim:romeo_arm_a\"\n",
              "interface = \"sim:romeo_arm_a\"\nnodes = [\"j1\", \"j2\"]\n") +
      "\n[buses.arm_c]\n"
      "interface = \"sim:romeo_arm_c\"\nnodes = [\"j3\"]\n\n[nodes.j3]\ntype = \"odrive\"\n"
      "node_id = 3\ngear_ratio = 9.0\ntorque_limit_Nm = 10.0\n";
  const Files f = write(dir, vehicle, kType);
  EXPECT_EQ(load_error(f.vehicle), "");
  const drivers::BusLayout l = vehicle::load_vehicle_can(vehicle::load_vehicle(f.vehicle));
  const drivers::NodeConfig* j3 = l.node("j3");
  ASSERT_NE(j3, nullptr);
  EXPECT_EQ(j3->kind, drivers::NodeKind::kQdd);
  EXPECT_EQ(j3->qdd.protocol, drivers::QddProtocol::kOdrive);
  EXPECT_EQ(j3->joint, 3);
  // The same type keeps merging key by key: a vehicle's cia402_cst j3 with one key set.
  const std::string same = kRomeo + "\n[nodes.j3]\ntype = \"cia402_cst\"\ngear_ratio = 50.0\n";
  const drivers::BusLayout k =
      vehicle::load_vehicle_can(vehicle::load_vehicle(write(dir, same, kType).vehicle));
  EXPECT_DOUBLE_EQ(k.node("j3")->scaling.gear_ratio, 50.0);
  EXPECT_EQ(k.node("j3")->pdo.tpdo_count, 1) << "the type's PDOs of the same type stay";
}

TEST(RobotType, TheUrdfIsResolvedFromTheFileThatSetsIt) {
  const VehicleDir dir;
  // One folder deeper than the vehicle file: "../../robots" is right only from the type's folder.
  const std::string type = replace(kType, "urdf = \"../robots/", "urdf = \"../../robots/");
  const std::string vehicle = replace(kRomeo, "robot_type = \"../robot_types/xr4000_puma560.toml\"",
                                      "robot_type = \"../robot_types/puma/xr4000_puma560.toml\"");
  dir.write_robot_type(std::string("puma/") + kTypeFile, type);
  const std::string urdf = (dir.root() / "robots" / "xr4000_puma560.urdf").string();
  EXPECT_EQ(vehicle::load_vehicle(dir.write("v.toml", vehicle)).robot.urdf_path, urdf);
  // A URDF the vehicle file sets is relative to the vehicle file.
  const std::string own = vehicle + "\n[robot]\nurdf = \"../robots/xr4000_puma560.urdf\"\n";
  EXPECT_EQ(vehicle::load_vehicle(dir.write("v.toml", own)).robot.urdf_path, urdf);
}

TEST(RobotType, AnErrorInTheTypeFileNamesTheTypeFileAndItsLine) {
  const VehicleDir dir;
  std::string type = replace(kType, "safe_state = \"zero_torque_brakes\"", "safe_state = \"panic\"");
  type = replace(type, "overrun_limit = 5", "overun_limit = 5");
  Files f = write(dir, kRomeo, type);
  std::string err = load_error(f.vehicle);
  EXPECT_NE(err.find(f.type + at_line(type, "safe_state") + ": limits.safe_state: invalid value: \"panic\""),
            std::string::npos)
      << err;
  EXPECT_NE(err.find(f.type + at_line(type, "overun_limit") + ": rt.overun_limit: unknown key"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find(f.vehicle), std::string::npos) << err;

  // The [nodes] loader too: a field, and a layout check across two nodes.
  type = replace(kType, "node_id = 3\n", "node_id = 300\n");
  f = write(dir, kRomeo, type);
  err = load_error(f.vehicle);
  EXPECT_NE(err.find(f.type + at_line(type, "node_id = 300") + ": nodes.j3.node_id: out of range: 300"),
            std::string::npos)
      << err;
  type = replace(kType, "rpdo = { cob_id = 0x202,", "rpdo = { cob_id = 0x201,");
  f = write(dir, kRomeo, type);
  err = load_error(f.vehicle);
  EXPECT_NE(
      err.find(f.type + at_line(type, "rpdo", "[nodes.j2]") +
               ": nodes.j2.rpdo.cob_id: duplicate COB-ID 0x201 on bus arm_a (also nodes.j1.rpdo.cob_id)"),
      std::string::npos)
      << err;
}

TEST(RobotType, AnErrorInTheVehicleFileNamesTheVehicleFile) {
  const VehicleDir dir;
  std::string vehicle = replace(kRomeo, "priority = 80", "priority = 120");
  Files f = write(dir, vehicle, kType);
  std::string err = load_error(f.vehicle);
  EXPECT_EQ(err,
            f.vehicle + at_line(vehicle, "priority") + ": rt.priority: out of range: 120 (allowed: 1..99)");
  vehicle = replace(kRomeo, "interface = \"sim:romeo_base\"", "interface = 5");
  f = write(dir, vehicle, kType);
  err = load_error(f.vehicle);
  EXPECT_NE(err.find(f.vehicle + at_line(vehicle, "interface = 5") +
                     ": buses.base.interface: wrong type: integer, expected string"),
            std::string::npos)
      << err;
  // A layout check on a value the vehicle file set.
  vehicle = kRomeo + "nodes = [\"base\", \"j9\"]\n";
  f = write(dir, vehicle, kType);
  err = load_error(f.vehicle);
  EXPECT_NE(err.find(f.vehicle + at_line(vehicle, "nodes = [\"base\", \"j9\"]") +
                     ": buses.base.nodes[1]: unknown node 'j9'"),
            std::string::npos)
      << err;
}

TEST(RobotType, AMissingOrBrokenTypeFileNamesTheRobotTypeLine) {
  const VehicleDir dir;
  const std::string missing = replace(kRomeo, "xr4000_puma560.toml", "nope.toml");
  const std::string path = dir.write("v.toml", missing);
  EXPECT_EQ(load_error(path), path + at_line(missing, "robot_type") +
                                  ": robot_type: robot-type file not found: " +
                                  (dir.root() / "robot_types" / "nope.toml").string() +
                                  " (allowed: a robot-type file, relative to the vehicle file's folder)");
  const std::string broken = replace(kType, "period_us = 1000", "period_us = = 1000");
  const Files f = write(dir, kRomeo, broken);
  const std::string prefix = f.vehicle + at_line(kRomeo, "robot_type") + ": robot_type: robot-type file " +
                             f.type + at_line(broken, "period_us") + ": syntax error: ";
  const std::string err = load_error(f.vehicle);
  EXPECT_EQ(err.substr(0, prefix.size()), prefix) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << "one issue, not the checks of a half document:\n" << err;
}

TEST(RobotType, ATypeFileHoldsNeitherANameNorARobotType) {
  const VehicleDir dir;
  const std::string type = "name = \"puma\"\nrobot_type = \"base.toml\"\n" + kType;
  const Files f = write(dir, kRomeo, type);
  const std::string err = load_error(f.vehicle);
  EXPECT_NE(err.find(f.type + ":1: name: not allowed in a robot-type file: a name is per vehicle (allowed: "
                              "only in the vehicle file)"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find(f.type + ":2: robot_type: not allowed in a robot-type file: robot types do not chain"),
            std::string::npos)
      << err;
}

TEST(RobotType, RobotTypeMustBeAString) {
  const VehicleDir dir;
  const std::string vehicle =
      replace(kRomeo, "robot_type = \"../robot_types/xr4000_puma560.toml\"", "robot_type = 3");
  const std::string path = dir.write("v.toml", vehicle);
  const std::string err = load_error(path);
  EXPECT_NE(
      err.find(path + at_line(vehicle, "robot_type") + ": robot_type: wrong type: integer, expected string"),
      std::string::npos)
      << err;
}

}  // namespace
}  // namespace tandem
