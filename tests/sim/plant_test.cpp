#include "sim/plant.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "sim/scene.hpp"

namespace tandem::sim {
namespace {

constexpr double kG = 9.81;
const char* kUrdf = "config/robots/xr4000_puma560.urdf";

Eigen::VectorXd q_nominal() {
  Eigen::VectorXd q(9);
  q << 0.3, -0.2, 0.1, 0.0, M_PI / 4, -M_PI, 0.0, M_PI / 4, 0.0;  // THEORY 6.1 q_n on a moved base
  return q;
}

// Holding the robot with MuJoCo's own bias forces leaves it at rest: the
// sensor then sees exactly the weight of everything beyond it.
TEST(Plant, SensorReadsToolWeightAtRest) {
  SceneSpec spec;
  spec.robot_urdf = kUrdf;
  Plant plant(spec);
  ASSERT_EQ(plant.dof(), 9);
  EXPECT_EQ(plant.joint_names()[0], "base_x");
  EXPECT_EQ(plant.joint_names()[8], "joint6");
  plant.set_state(q_nominal(), Eigen::VectorXd::Zero(9));
  mjData* d = plant.data();
  const mjModel* m = plant.model();
  for (int i = 0; i < m->nv; ++i) d->qfrc_applied[i] = d->qfrc_bias[i];
  mj_forward(m, d);
  for (int i = 0; i < m->nv; ++i) ASSERT_NEAR(d->qacc[i], 0.0, 1e-8);

  const Vec6 w = plant.sensor_wrench();
  const Eigen::Isometry3d T_ws = plant.T_world_sensor();
  const Eigen::Vector3d f_world = T_ws.linear() * w.tail<3>();
  const double m_beyond = 0.35 + 0.2;  // sensor + tool (THEORY 8.5)
  EXPECT_NEAR(f_world.z(), m_beyond * kG, 1e-9);
  EXPECT_NEAR(f_world.head<2>().norm(), 0.0, 1e-9);
  // Moment about the sensor origin = Σ (c_i - s) × (m_i g ẑ), from the COMs.
  Eigen::Vector3d n_world = Eigen::Vector3d::Zero();
  for (const char* body : {"ft_sensor", "tool"}) {
    const int b = mj_name2id(m, mjOBJ_BODY, body);
    const Eigen::Vector3d c(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]);
    n_world += (c - T_ws.translation()).cross(Eigen::Vector3d(0, 0, m->body_mass[b] * kG));
  }
  EXPECT_LT((T_ws.linear() * w.head<3>() - n_world).norm(), 1e-9);
}

// The robot at q_n with a thin board (world x) just touching its tool tip,
// and joint damping that MuJoCo integrates implicitly to settle the contact
// (explicit damping on the light wrist would be unstable at 0.5 ms).
Plant plant_at_board(SceneSpec spec) {
  Plant probe(spec);
  probe.set_state(q_nominal(), Eigen::VectorXd::Zero(9));
  const Eigen::Vector3d p_tool = probe.T_world_tool().translation();
  Surface board;
  board.name = "board";
  board.half_size_m = {0.01, 0.5, 0.5};  // thin in world x
  board.p_world_m = p_tool + Eigen::Vector3d(spec.tool_tip_radius_m + 0.01 - 1e-4, 0.0, 0.0);
  spec.surfaces.push_back(board);
  Plant plant(spec);
  plant.set_state(q_nominal(), Eigen::VectorXd::Zero(9));
  mjModel* m = const_cast<mjModel*>(plant.model());
  for (int i = 0; i < m->nv; ++i) m->dof_damping[i] = 20.0;
  return plant;
}

// One 1 ms step holding the robot with MuJoCo's bias forces and pushing the
// tool body with `push_N` (world) through MuJoCo's own Jacobian.
void step_pushing_tool(Plant& plant, const Eigen::Vector3d& push_N) {
  const mjModel* m = plant.model();
  const mjData* d = plant.data();
  const int tool = mj_name2id(m, mjOBJ_BODY, "tool");
  std::vector<double> jacp(3 * static_cast<std::size_t>(m->nv));
  Eigen::VectorXd tau(m->nv);
  mj_jacBody(m, d, jacp.data(), nullptr, tool);
  for (int i = 0; i < m->nv; ++i) {
    double jtf = 0.0;
    for (int r = 0; r < 3; ++r) jtf += jacp[static_cast<std::size_t>(r * m->nv + i)] * push_N(r);
    tau(i) = d->qfrc_bias[i] + jtf;
  }
  plant.step(tau, 1e-3);
}

// Pushing the tool tip into a board with a known force (via MuJoCo's own
// Jacobian) settles to a contact force equal to the push, and the sensor
// reads push + tool weight.
TEST(Plant, ContactForceMatchesPushAndSensor) {
  SceneSpec spec;
  spec.robot_urdf = kUrdf;
  spec.contact.friction = 0.0;
  Plant plant = plant_at_board(spec);
  const Eigen::Vector3d push(20.0, 0.0, 0.0);
  // Means over the last second (the sensor also sees the small inertial
  // load of any residual motion).
  Vec6 c_mean = Vec6::Zero();
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4000; ++k) {  // 4 s at 1 ms
    step_pushing_tool(plant, push);
    if (k >= 3000) {
      c_mean += plant.contact_wrench_world() / 1000.0;
      f_mean += plant.T_world_sensor().linear() * plant.sensor_wrench().tail<3>() / 1000.0;
    }
  }
  EXPECT_NEAR(c_mean(3), 20.0, 1e-2);
  EXPECT_NEAR(c_mean.tail<2>().norm(), 0.0, 1e-2);
  EXPECT_NEAR(f_mean.x(), 20.0, 1e-2);
  EXPECT_NEAR(f_mean.z(), 0.55 * kG, 1e-2);
}

// The tip's Coulomb friction (bristle model, μ = 0.4) against a 20 N push
// into the board: a 5 N tangential push sticks (the tip moves by the pad's
// 0.5 mm deflection and then no more) and the contact and the sensor both
// carry it; a 9 N push exceeds μ f_n = 8 N, the tip slides and the
// contact's tangential force is μ f_n.
struct Dragged {
  Eigen::Vector3d contact_force = Eigen::Vector3d::Zero();  ///< mean over the last 0.5 s, tip on board
  Eigen::Vector3d sensed_force = Eigen::Vector3d::Zero();   ///< same, world
  double travel_y_m = 0.0;                                  ///< since the drag began
  double late_travel_y_m = 0.0;                             ///< over the last 0.5 s
};
Dragged drag_tip(double tangential_N) {
  SceneSpec spec;
  spec.robot_urdf = kUrdf;
  spec.contact.friction = 0.4;
  spec.contact.friction_model = FrictionModel::kBristle;
  Plant plant = plant_at_board(spec);
  Dragged r;
  double y0 = 0.0, y_late = 0.0;
  const int drag_from = 2000, late_from = 3000,
            end = 3500;  // ms: pressed 2 s, then dragged along world y too
  for (int k = 0; k < end; ++k) {
    step_pushing_tool(plant, Eigen::Vector3d(20.0, k >= drag_from ? tangential_N : 0.0, 0.0));
    const double y = plant.T_world_tool().translation().y();
    if (k == drag_from) y0 = y;
    if (k == late_from) y_late = y;
    if (k >= late_from) {
      r.contact_force += plant.contact_wrench_world().tail<3>() / (end - late_from);
      r.sensed_force += plant.T_world_sensor().linear() * plant.sensor_wrench().tail<3>() / (end - late_from);
    }
  }
  const double y_end = plant.T_world_tool().translation().y();
  r.travel_y_m = y_end - y0;
  r.late_travel_y_m = y_end - y_late;
  return r;
}

TEST(Plant, TipFrictionSticksBelowTheConeAndSensorCarriesIt) {
  const Dragged r = drag_tip(5.0);
  EXPECT_NEAR(r.contact_force.x(), 20.0, 0.1);
  // The joints' damping carries a little of the push while the pad deflects.
  EXPECT_NEAR(r.contact_force.y(), 5.0, 0.1);
  EXPECT_NEAR(r.sensed_force.y(), r.contact_force.y(), 0.01);
  EXPECT_LT(std::abs(r.travel_y_m), 1e-3);
  EXPECT_LT(std::abs(r.late_travel_y_m), 1e-5);  // stuck: no creep
}

TEST(Plant, TipFrictionSlidesAtMuTimesTheNormalForce) {
  const Dragged r = drag_tip(9.0);
  EXPECT_NEAR(r.contact_force.x(), 20.0, 0.5);
  EXPECT_NEAR(r.contact_force.y(), 0.4 * r.contact_force.x(), 0.02);
  EXPECT_GT(r.late_travel_y_m, 1e-3);
}

TEST(Plant, MismatchAndErrors) {
  SceneSpec spec;
  spec.robot_urdf = kUrdf;
  spec.mismatch.payload_kg = 1.0;
  Plant plant(spec);
  EXPECT_NEAR(plant.model()->body_mass[mj_name2id(plant.model(), mjOBJ_BODY, "tool")], 1.2, 1e-12);
  spec.armature = {1.0, 2.0};
  EXPECT_THROW(Plant{spec}, SceneError);
  spec.armature.clear();
  spec.tool_link = "no_such_link";
  EXPECT_THROW(Plant{spec}, SceneError);
  spec.robot_urdf = "config/robots/missing.urdf";
  EXPECT_THROW(Plant{spec}, SceneError);
}

// The scene is spliced into the robot URDF as XML: the surfaces hang from
// the root link (the one no joint has as child), not from the first
// `<link name=` of the text, which here is a comment and then a child link.
TEST(SceneUrdf, SurfacesHangFromTheRootLinkWhereverItStands) {
  const std::string path = ::testing::TempDir() + "scene_root_" + std::to_string(::getpid()) + ".urdf";
  std::ofstream(path) << R"(<?xml version="1.0"?>
<robot name="r">
  <!-- <link name="decoy"/> -->
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <link name="base"/>
  <link name="tool"><inertial><mass value="0.2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j2" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0 0 0.3"/></joint>
</robot>
)";
  SceneSpec spec;
  spec.robot_urdf = path;
  spec.surfaces.push_back(Surface{});
  const std::string urdf = scene_urdf(spec);
  const auto joint = urdf.find("<joint name=\"surface_board_joint\"");
  ASSERT_NE(joint, std::string::npos) << urdf;
  const auto end = urdf.find("</joint>", joint);
  const std::string element = urdf.substr(joint, end - joint);
  EXPECT_NE(element.find("<parent link=\"base\""), std::string::npos) << element;
  EXPECT_NE(urdf.find("<parent link=\"tool\""), std::string::npos);  // the tool tip on the tool link
  spec.tool_link = "no_such_link";
  EXPECT_THROW((void)scene_urdf(spec), SceneError);
  std::ofstream(path) << "<robot name=\"r\"><link name=\"a\"></robot>";
  EXPECT_THROW((void)scene_urdf(spec), SceneError);  // not XML: names the file and line
  std::remove(path.c_str());
}

}  // namespace
}  // namespace tandem::sim
