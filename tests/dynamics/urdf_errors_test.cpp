// Every bad robot description gives its own ModelError naming the file, the
// element and the reason (issue 3), and the good files load as THEORY.md 8 says.
#include <gtest/gtest.h>

#include <fstream>

#include "dynamics/urdf/urdf_model.hpp"
#include "tests/dynamics/support.hpp"

namespace tandem::dynamics {
namespace {

const char* const kLink = R"(<link name="%s"><inertial><mass value="1"/>
  <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>)";

/// Concatenation by append(): GCC 12 gives a false -Wrestrict on `"literal" + std::string`.
template <typename... T>
std::string cat(const T&... parts) {
  std::string s;
  (s.append(parts), ...);
  return s;
}

std::string link(const std::string& name) {
  std::string s = kLink;
  return s.replace(s.find("%s"), 2, name);
}
// Built with append(): GCC 12 gives a false -Wrestrict on `"literal" + std::string` chains.
std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child) {
  std::string s("<joint name=\"");
  s.append(name).append("\" type=\"").append(type).append("\"><parent link=\"").append(parent);
  s.append("\"/><child link=\"").append(child);
  s.append("\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>");
  return s;
}
const std::string kWorld = "<link name=\"w\"/>";

std::string robot(const std::string& body) {
  std::string s("<?xml version=\"1.0\"?><robot name=\"r\">");
  return s.append(body).append("</robot>");
}

/// Expects a ModelError whose message holds the source, the element and the reason.
void expect_error(const std::string& xml, const std::string& element, const std::string& reason,
                  const ModelOptions& opt = {}) {
  try {
    (void)urdf_model_from_string(xml, "bad.urdf", opt);
    ADD_FAILURE() << "no ModelError for " << element;
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.urdf: ", 0), 0u) << what;
    EXPECT_NE(what.find(element), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

TEST(UrdfErrors, Malformed) {
  expect_error("<robot name=\"r\"><link name=\"a\"></robot>", "<robot>", "malformed URDF");
  expect_error("not xml at all", "<robot>", "malformed URDF");
}

TEST(UrdfErrors, Loop) {
  expect_error(robot(cat(kWorld, link("a"), link("b"), joint("j1", "revolute", "w", "a"),
                         joint("j2", "revolute", "a", "b"), joint("j3", "revolute", "b", "a"))),
               "joint 'j3'", "kinematic loop");
  expect_error(
      robot(cat(link("a"), link("b"), joint("j1", "revolute", "a", "b"), joint("j2", "revolute", "b", "a"))),
      "link 'a'", "kinematic loop");  // a pure cycle: every link has one parent, none is the root
}

TEST(UrdfErrors, UnsupportedJointType) {
  expect_error(robot(cat(kWorld, link("a"), joint("free", "floating", "w", "a"))), "joint 'free'",
               "type 'floating' is not supported");
  expect_error(robot(cat(kWorld, link("a"), joint("pl", "planar", "w", "a"))), "joint 'pl'",
               "type 'planar' is not supported");
}

TEST(UrdfErrors, ZeroMass) {
  expect_error(robot(cat(std::string("<link name=\"w\"/><link name=\"a\"><inertial><mass "
                                     "value=\"0\"/><inertia ixx=\"0.1\" ixy=\"0\" "
                                     "ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>"),
                         joint("j", "revolute", "w", "a"))),
               "link 'a' <inertial>", "is not positive");
}

TEST(UrdfErrors, ZeroInertia) {
  expect_error(
      robot(cat(
          std::string(
              "<link name=\"w\"/><link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"0\" ixy=\"0\" "
              "ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>"),
          joint("j", "revolute", "w", "a"))),
      "link 'a' <inertial>", "inertia is zero");
}

TEST(UrdfErrors, NonPositiveDefiniteInertia) {
  expect_error(robot(cat(std::string("<link name=\"w\"/><link name=\"a\"><inertial><mass "
                                     "value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0.5\" "
                                     "ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>"),
                         joint("j", "revolute", "w", "a"))),
               "link 'a' <inertial>", "not positive definite");
}

TEST(UrdfErrors, MoreJointsThanCompileTimeMaximum) {
  std::string body = "<link name=\"l0\"/>";
  for (int i = 1; i <= kMaxDof + 1; ++i) {
    const std::string li = cat(std::string("l"), std::to_string(i)),
                      lp = cat(std::string("l"), std::to_string(i - 1));
    body.append(link(li)).append(joint(cat(std::string("j"), std::to_string(i)), "revolute", lp, li));
  }
  expect_error(
      robot(body), "joint 'j" + std::to_string(kMaxDof + 1) + "'",
      "more moving joints than the compile-time maximum (allowed: at most " + std::to_string(kMaxDof) + ")");
}

TEST(UrdfErrors, JointThatMovesNoMass) {
  expect_error(robot(cat(kWorld, std::string("<link name=\"a\"/>"), joint("j", "revolute", "w", "a"))),
               "joint 'j'", "moves no mass");
}

TEST(UrdfErrors, ArmatureOfWrongLength) {
  ModelOptions opt;
  opt.armature = {0.1, 0.2};
  expect_error(robot(cat(kWorld, link("a"), joint("j", "revolute", "w", "a"))), "armature",
               "has 2 values for 1 moving joints", opt);
}

TEST(UrdfErrors, MissingFileAndUnknownFrame) {
  try {
    (void)load_urdf_model("/nonexistent/robot.urdf");
    ADD_FAILURE();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf: <file>: cannot be read"),
              std::string::npos);
  }
  const Model m = load_urdf_model(testing::robot_path("puma560.urdf"));
  try {
    (void)m.frame("nope");
    ADD_FAILURE();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'nope': no such link (allowed: base_link, link1"),
              std::string::npos)
        << e.what();
  }
}

TEST(UrdfModel, RobotsLoadAsTheorySays) {
  const Model arm = load_urdf_model(testing::robot_path("puma560.urdf"));
  EXPECT_EQ(arm.n, 6);
  EXPECT_NEAR(arm.total_mass_kg, 23.451, 1e-12);
  const Model v = load_urdf_model(testing::robot_path("xr4000_puma560.urdf"));
  ASSERT_EQ(v.n, 9);
  const std::vector<std::string> names = {"base_x", "base_y", "base_theta", "joint1", "joint2",
                                          "joint3", "joint4", "joint5",     "joint6"};
  EXPECT_EQ(v.joint_names, names);
  EXPECT_EQ(v.type[0], JointType::kPrismatic);
  EXPECT_EQ(v.type[2], JointType::kRevolute);
  EXPECT_FALSE(std::isfinite(v.q_max[2]));  // continuous yaw
  // Sensor (0.35) and tool (0.2) merged into link 6 (0.09).
  EXPECT_NEAR(v.inertia[8].m, 0.64, 1e-12);
  EXPECT_NEAR(v.total_mass_kg, 190 + 23.451 + 0.55 + 2e-9, 1e-9);
  const OpFrame tool = v.frame("tool");
  EXPECT_EQ(tool.body, 8);
  EXPECT_NEAR(tool.T_body_frame.p.z(), 0.05625 + 0.035 + 0.1, 1e-15);
  EXPECT_EQ(v.frame("ft_sensor").body, 8);
  EXPECT_EQ(v.frame("world_frame").body, -1);
  EXPECT_NEAR(v.frame("flange", Vec3(0, 0, 0.01)).T_body_frame.p.z(), 0.06625, 1e-15);
}

}  // namespace
}  // namespace tandem::dynamics
