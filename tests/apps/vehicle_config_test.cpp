#include "vehicle/vehicle_config.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tests/apps/vehicle_test_util.hpp"

namespace tandem {
namespace {

using testing::VehicleDir;

// romeo written out in full: these tests edit fields of every section in
// one text (the shipped romeo.toml is read on its robot type).
const std::string kRomeo = testing::flat_vehicle_text("romeo");

/// Only the required fields.
const std::string kMinimal = R"(name = "mini"
[robot]
urdf = "../robots/xr4000_puma560.urdf"
armature_kg_m2 = [0, 0, 0, 0, 0, 0, 0, 0, 0]
q_nominal = [0, 0, 0, 0, 0, 0, 0, 0, 0]
[limits]
q_min = [-1, -1, -1, -1, -1, -1, -1, -1, -1]
q_max = [1, 1, 1, 1, 1, 1, 1, 1, 1]
dq_max = [1, 1, 1, 1, 1, 1, 1, 1, 1]
tau_max = [1, 1, 1, 1, 1, 1, 1, 1, 1]
)";

/// Replaces the first occurrence of `from` in `text` (the test fails if absent,
/// so a changed vehicle file cannot make a test vacuous).
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: \"" << from << "\" not in the vehicle file";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// 1-based line of the first line starting with `prefix`.
std::size_t line_starting(const std::string& text, const std::string& prefix) {
  std::size_t line = 1;
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text.compare(pos, prefix.size(), prefix) == 0) return line;
    pos = text.find('\n', pos);
    if (pos == std::string::npos) break;
    ++pos;
    ++line;
  }
  ADD_FAILURE() << "no line starts with " << prefix;
  return 0;
}

/// what() of the ConfigError from loading `text`, or "" if it loaded.
std::string load_error(const VehicleDir& dir, const std::string& text, std::string* path_out = nullptr) {
  const std::string path = dir.write("v.toml", text);
  if (path_out != nullptr) *path_out = path;
  try {
    (void)vehicle::load_vehicle(path);
  } catch (const schema::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleConfig, ShippedFilesLoad) {
  for (const char* name : {"romeo", "juliet"}) {
    const vehicle::VehicleConfig c = vehicle::load_vehicle(std::string("config/vehicles/") + name + ".toml");
    EXPECT_EQ(c.name, name);
    EXPECT_EQ(c.rt.period_ns, 1'000'000);
    EXPECT_EQ(c.rt.rights, vehicle::RightsPolicy::kEnforce);
    EXPECT_EQ(c.robot.operational_frame, "tool");
    EXPECT_DOUBLE_EQ(c.robot.armature_kg_m2[4], 2.3248);
    EXPECT_EQ(c.gains, gains::default_gains()) << "shipped gains are the THEORY defaults";
    EXPECT_LT(c.limits.q_min[4], c.limits.q_max[4]);
    EXPECT_NE(c.doc, nullptr);
    EXPECT_NE(c.robot.urdf_path.find("robots/xr4000_puma560.urdf"), std::string::npos);
  }
}

TEST(VehicleConfig, DefaultsFillOmittedFields) {
  const VehicleDir dir;
  const vehicle::VehicleConfig c = vehicle::load_vehicle(dir.write("mini.toml", kMinimal));
  EXPECT_EQ(c.rt.priority, 80);
  EXPECT_EQ(c.rt.overrun_limit, 5);
  EXPECT_EQ(c.rt.rights, vehicle::RightsPolicy::kEnforce);
  EXPECT_EQ(c.lcm.url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(c.gains, gains::default_gains());
  EXPECT_DOUBLE_EQ(c.limits.q_min[0], -1.0) << "integers are accepted for float fields";
}

TEST(VehicleConfig, MissingFieldNamesTheSectionLine) {
  const VehicleDir dir;
  std::string path;
  const std::string text = replace(kRomeo, "urdf = \"../robots/xr4000_puma560.urdf\"\n", "");
  const std::string err = load_error(dir, text, &path);
  EXPECT_EQ(err, path + ":" + std::to_string(line_starting(text, "[robot]")) +
                     ": robot.urdf: missing required field (string)");
}

TEST(VehicleConfig, OutOfRangeValue) {
  const VehicleDir dir;
  std::string path;
  const std::string text = replace(kRomeo, "priority = 80", "priority = 120");
  const std::string err = load_error(dir, text, &path);
  EXPECT_EQ(err, path + ":" + std::to_string(line_starting(text, "priority")) +
                     ": rt.priority: out of range: 120 (allowed: 1..99)");
}

TEST(VehicleConfig, GainOutOfRangeUsesTheGainsTable) {
  const VehicleDir dir;
  const std::string text = replace(kRomeo, "force_kf = 0.2", "force_kf = 7.5");
  const std::string err = load_error(dir, text);
  EXPECT_NE(err.find(":" + std::to_string(line_starting(text, "force_kf")) +
                     ": gains.force_kf: out of range: 7.5 (allowed: 0..2)"),
            std::string::npos)
      << err;
}

TEST(VehicleConfig, WrongType) {
  const VehicleDir dir;
  std::string path;
  const std::string text = replace(kRomeo, "period_us = 1000", "period_us = \"fast\"");
  const std::string err = load_error(dir, text, &path);
  EXPECT_EQ(err, path + ":" + std::to_string(line_starting(text, "period_us")) +
                     ": rt.period_us: wrong type: string, expected integer (allowed: 100..100000)");
}

TEST(VehicleConfig, UnknownKeysAreErrors) {
  const VehicleDir dir;
  std::string path;
  const std::string text = replace(kRomeo, "overrun_limit = 5", "overun_limit = 5");
  const std::string err = load_error(dir, text, &path);
  const std::string line = std::to_string(line_starting(text, "overun_limit"));
  EXPECT_NE(
      err.find(path + ":" + line + ": rt.overun_limit: unknown key (allowed: core, priority, period_us, "),
      std::string::npos)
      << err;
  // The misspelt key also leaves the real one at its default, which is fine;
  // an unknown section is reported at the top level too.
  const std::string err2 = load_error(dir, kRomeo + "\n[telemetry]\nrate = 3\n");
  EXPECT_NE(err2.find(": telemetry: unknown key (allowed: name, robot_type, rt, robot, limits, gains, lcm, "
                      "buses, nodes)"),
            std::string::npos)
      << err2;
}

TEST(VehicleConfig, InvalidEnumListsChoices) {
  const VehicleDir dir;
  const std::string err = load_error(dir, replace(kRomeo, "rights = \"enforce\"", "rights = \"sometimes\""));
  EXPECT_NE(err.find("rt.rights: invalid value: \"sometimes\" (allowed: one of: enforce, best_effort)"),
            std::string::npos)
      << err;
}

TEST(VehicleConfig, ArrayLengthAndElements) {
  const VehicleDir dir;
  const std::string short_arm =
      replace(kRomeo, "armature_kg_m2 = [0.0, 0.0, 0.0, ", "armature_kg_m2 = [0.0, 0.0, ");
  EXPECT_NE(load_error(dir, short_arm)
                .find("robot.armature_kg_m2: wrong length: 8 elements (allowed: 9 floats in 0..100, one per "
                      "joint like the other per-joint arrays)"),
            std::string::npos);
  const std::string bad_elem = replace(kRomeo, "dq_max = [1.0, 1.0, 1.5,", "dq_max = [1.0, \"x\", -1.5,");
  const std::string err = load_error(dir, bad_elem);
  EXPECT_NE(err.find("limits.dq_max[1]: wrong type: string, expected float"), std::string::npos) << err;
  EXPECT_NE(err.find("limits.dq_max[2]: out of range: -1.5 (allowed: floats in 0..100)"), std::string::npos)
      << err;
}

/// kMinimal with every per-joint array of `n` entries.
std::string minimal_with_joints(std::size_t n) {
  std::string zeros, ones, minus;
  for (std::size_t i = 0; i < n; ++i) {
    zeros += i ? ", 0" : "0";
    ones += i ? ", 1" : "1";
    minus += i ? ", -1" : "-1";
  }
  return "name = \"mini\"\n[robot]\nurdf = \"../robots/xr4000_puma560.urdf\"\narmature_kg_m2 = [" + zeros +
         "]\nq_nominal = [" + zeros + "]\n[limits]\nq_min = [" + minus + "]\nq_max = [" + ones +
         "]\ndq_max = [" + ones + "]\ntau_max = [" + ones + "]\n";
}

TEST(VehicleConfig, JointCountIsTheLengthOfThePerJointArrays) {
  const VehicleDir dir;
  for (const std::size_t n : {vehicle::kMinJoints, std::size_t{9}, std::size_t{10}, vehicle::kMaxJoints}) {
    const vehicle::VehicleConfig c = vehicle::load_vehicle(dir.write("n.toml", minimal_with_joints(n)));
    EXPECT_EQ(c.n_joints, n);
    EXPECT_EQ(c.limits.tau_max.size(), n);
    EXPECT_EQ(c.robot.q_nominal.size(), n);
  }
  for (const std::size_t n : {vehicle::kMinJoints - 1, vehicle::kMaxJoints + 1}) {
    const std::string err = load_error(dir, minimal_with_joints(n));
    EXPECT_NE(err.find("robot.armature_kg_m2: " + std::to_string(n) + " entries: the vehicle would have " +
                       std::to_string(n) + " joints"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("limits.tau_max: " + std::to_string(n) + " entries"), std::string::npos) << err;
    EXPECT_NE(err.find("(allowed: 4..16 joints: x_b, y_b, theta_b and 1..13 arm joints)"), std::string::npos)
        << err;
  }
  // One array of another length is the one named (not the five that agree).
  const std::string err =
      load_error(dir, replace(minimal_with_joints(10), "tau_max = [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]",
                              "tau_max = [1, 1, 1, 1, 1, 1, 1, 1, 1]"));
  EXPECT_NE(err.find("limits.tau_max: wrong length: 9 elements (allowed: 10 floats"), std::string::npos)
      << err;
  EXPECT_EQ(err.find("q_nominal"), std::string::npos) << err;
  // An empty array is a wrong length too (it would leave the limits unread),
  // and six empty ones give no joint count at all.
  const std::string one_empty = load_error(
      dir, replace(minimal_with_joints(10), "tau_max = [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]", "tau_max = []"));
  EXPECT_NE(one_empty.find("limits.tau_max: wrong length: 0 elements (allowed: 10 floats"), std::string::npos)
      << one_empty;
  std::string all_empty = minimal_with_joints(4);
  for (const char* key : {"armature_kg_m2", "q_nominal"})
    all_empty = replace(all_empty, std::string(key) + " = [0, 0, 0, 0]", std::string(key) + " = []");
  for (const char* key : {"q_max", "dq_max", "tau_max"})
    all_empty = replace(all_empty, std::string(key) + " = [1, 1, 1, 1]", std::string(key) + " = []");
  all_empty = replace(all_empty, "q_min = [-1, -1, -1, -1]", "q_min = []");
  const std::string none = load_error(dir, all_empty);
  EXPECT_NE(none.find("limits.tau_max: empty (allowed: one entry per joint, 4..16 joints"), std::string::npos)
      << none;
}

TEST(VehicleConfig, CrossFieldChecks) {
  const VehicleDir dir;
  std::string text = replace(kRomeo, "q_max = [50.0,", "q_max = [-60.0,");
  text = replace(text, "name = \"romeo\"", "name = \"Romeo X\"");
  text = replace(text, "xr4000_puma560.urdf", "no_such_robot.urdf");
  const std::string err = load_error(dir, text);
  EXPECT_NE(err.find("limits.q_max[0]: not above limits.q_min[0] (allowed: q_max > q_min)"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("name: invalid name: \"Romeo X\" (allowed: [a-z0-9_]+, not empty)"), std::string::npos)
      << err;
  EXPECT_NE(err.find("robot.urdf: file not found: "), std::string::npos) << err;
}

TEST(VehicleConfig, SyntaxErrorHasFileAndLine) {
  const VehicleDir dir;
  std::string path;
  const std::string text = replace(kRomeo, "priority = 80", "priority = = 80");
  const std::string err = load_error(dir, text, &path);
  const std::string prefix =
      path + ":" + std::to_string(line_starting(text, "priority")) + ": syntax error: ";
  EXPECT_EQ(err.substr(0, prefix.size()), prefix) << err;
}

TEST(VehicleConfig, EveryProblemOfAFileIsReported) {
  const VehicleDir dir;
  std::string text = replace(kRomeo, "priority = 80", "priority = 0");
  text = replace(text, "core = 1", "core = \"one\"");
  text = replace(text, "telemetry_decimation = 1", "telemetry_decimaton = 1");
  text = replace(text, "operational_frame = \"tool\"\n", "operational_frame = \"tool\"\ncolour = \"red\"\n");
  text = replace(text, "safe_state = \"zero_torque_brakes\"", "safe_state = \"panic\"");
  const std::string err = load_error(dir, text);
  EXPECT_NE(err.find("rt.priority: out of range: 0"), std::string::npos) << err;
  EXPECT_NE(err.find("rt.core: wrong type: string"), std::string::npos) << err;
  EXPECT_NE(err.find("lcm.telemetry_decimaton: unknown key"), std::string::npos) << err;
  EXPECT_NE(err.find("robot.colour: unknown key"), std::string::npos) << err;
  EXPECT_NE(err.find("limits.safe_state: invalid value: \"panic\""), std::string::npos) << err;
  // One line per issue, each `file:line: field: reason`.
  const std::regex issue_line(R"(^[^:\n]+:[0-9]+: [a-z_.]+: .+$)");
  std::size_t lines = 0;
  std::size_t start = 0;
  while (start < err.size()) {
    const std::size_t end = std::min(err.find('\n', start), err.size());
    EXPECT_TRUE(std::regex_match(err.substr(start, end - start), issue_line))
        << err.substr(start, end - start);
    ++lines;
    start = end + 1;
  }
  EXPECT_EQ(lines, 5u) << err;
}

TEST(VehicleConfig, BusesAndNodesAreKeptWithSourceLines) {
  const VehicleDir dir;
  // kMinimal, not romeo.toml: the shipped files have [buses]/[nodes] of their own.
  const std::string text = kMinimal + "\n[buses.can0]\nbitrate = 1000000\n\n[nodes.j1]\nbus = \"can0\"\n";
  const vehicle::VehicleConfig c = vehicle::load_vehicle(dir.write("can.toml", text));
  ASSERT_NE(c.doc, nullptr);
  const toml::node* bus = c.doc->at_path("nodes.j1.bus").node();
  ASSERT_NE(bus, nullptr);
  EXPECT_EQ(schema::line_of(*bus), line_starting(text, "bus = \"can0\""));
  // ... but they must still be tables.
  EXPECT_NE(load_error(dir, replace(kMinimal, "name = \"mini\"", "name = \"mini\"\nbuses = 3"))
                .find("buses: wrong type: expected a table [buses]"),
            std::string::npos);
}

}  // namespace
}  // namespace tandem
