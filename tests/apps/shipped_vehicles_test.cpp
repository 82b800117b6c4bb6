// The shipped vehicle files, each read on its robot type, load to exactly
// what they loaded to when each was written out in full (issue 14): the
// copies in tests/apps/data/<name>_flat.toml are those files (benvolio's: juliet's with its name, buses, core
// and priority), their URDF path made relative to that folder. Every field of the VehicleConfig and of the
// bus layout is compared, and the bus-load table tandem-canbus prints.
#include <gtest/gtest.h>

#include <string>

#include "drivers/can/bus_load.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem {
namespace {

void expect_same(const vehicle::VehicleConfig& a, const vehicle::VehicleConfig& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.n_joints, b.n_joints);
  EXPECT_EQ(a.rt.core, b.rt.core);
  EXPECT_EQ(a.rt.priority, b.rt.priority);
  EXPECT_EQ(a.rt.period_ns, b.rt.period_ns);
  EXPECT_EQ(a.rt.overrun_limit, b.rt.overrun_limit);
  EXPECT_EQ(a.rt.feedback_timeout_ms, b.rt.feedback_timeout_ms);
  EXPECT_EQ(a.rt.rights, b.rt.rights);
  EXPECT_EQ(a.rt.cpu_dma_latency_us, b.rt.cpu_dma_latency_us);
  EXPECT_EQ(a.robot.urdf_path, b.robot.urdf_path);
  EXPECT_EQ(a.robot.operational_frame, b.robot.operational_frame);
  EXPECT_EQ(a.robot.armature_kg_m2, b.robot.armature_kg_m2);
  EXPECT_EQ(a.robot.effective_mass_cap_kg, b.robot.effective_mass_cap_kg);
  EXPECT_EQ(a.robot.char_length_m, b.robot.char_length_m);
  EXPECT_EQ(a.robot.q_nominal, b.robot.q_nominal);
  EXPECT_EQ(a.robot.sensor_frame, b.robot.sensor_frame);
  EXPECT_EQ(a.robot.wrist_frame, b.robot.wrist_frame);
  EXPECT_EQ(a.robot.tool_mass_kg, b.robot.tool_mass_kg);
  EXPECT_EQ(a.robot.tool_com_sensor_m, b.robot.tool_com_sensor_m);
  EXPECT_EQ(a.limits.q_min, b.limits.q_min);
  EXPECT_EQ(a.limits.q_max, b.limits.q_max);
  EXPECT_EQ(a.limits.dq_max, b.limits.dq_max);
  EXPECT_EQ(a.limits.tau_max, b.limits.tau_max);
  EXPECT_EQ(a.limits.fstar_linear_max_m_s2, b.limits.fstar_linear_max_m_s2);
  EXPECT_EQ(a.limits.fstar_angular_max_rad_s2, b.limits.fstar_angular_max_rad_s2);
  EXPECT_EQ(a.limits.safe_state, b.limits.safe_state);
  EXPECT_EQ(a.limits.safe_damping_Nms_rad, b.limits.safe_damping_Nms_rad);
  EXPECT_EQ(a.gains, b.gains);
  EXPECT_EQ(a.lcm.url, b.lcm.url);
  EXPECT_EQ(a.lcm.telemetry_decimation, b.lcm.telemetry_decimation);
}

void expect_same(const drivers::PdoMapping& a, const drivers::PdoMapping& b, const std::string& what) {
  EXPECT_EQ(a.cob_id, b.cob_id) << what;
  EXPECT_EQ(a.fd, b.fd) << what;
  ASSERT_EQ(a.count, b.count) << what;
  for (std::size_t i = 0; i < a.entries.size(); ++i) {
    EXPECT_EQ(a.entries[i].object, b.entries[i].object) << what << " entry " << i;
    EXPECT_EQ(a.entries[i].offset, b.entries[i].offset) << what << " entry " << i;
  }
}

void expect_same(const drivers::NodeConfig& a, const drivers::NodeConfig& b) {
  const std::string& n = a.name;
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.kind, b.kind) << n;
  EXPECT_EQ(a.node_id, b.node_id) << n;
  EXPECT_EQ(a.joint, b.joint) << n;
  EXPECT_EQ(a.pdo.node_id, b.pdo.node_id) << n;
  expect_same(a.pdo.rpdo, b.pdo.rpdo, n + ".rpdo");
  EXPECT_EQ(a.pdo.tpdo_count, b.pdo.tpdo_count) << n;
  for (std::size_t i = 0; i < a.pdo.tpdo.size(); ++i)
    expect_same(a.pdo.tpdo[i], b.pdo.tpdo[i], n + ".tpdo[" + std::to_string(i) + "]");
  EXPECT_EQ(a.pdo.heartbeat_timeout_ns, b.pdo.heartbeat_timeout_ns) << n;
  EXPECT_EQ(a.scaling.counts_per_rev, b.scaling.counts_per_rev) << n;
  EXPECT_EQ(a.scaling.gear_ratio, b.scaling.gear_ratio) << n;
  EXPECT_EQ(a.scaling.torque_constant_Nm_A, b.scaling.torque_constant_Nm_A) << n;
  EXPECT_EQ(a.scaling.rated_torque_Nm, b.scaling.rated_torque_Nm) << n;
  EXPECT_EQ(a.heartbeat_period_ms, b.heartbeat_period_ms) << n;
  EXPECT_EQ(a.ft.cob_id_a, b.ft.cob_id_a) << n;
  EXPECT_EQ(a.ft.cob_id_b, b.ft.cob_id_b) << n;
  EXPECT_EQ(a.ft.cob_id_command, b.ft.cob_id_command) << n;
  EXPECT_EQ(a.ft.channel_bytes, b.ft.channel_bytes) << n;
  EXPECT_EQ(a.ft.counts_per_N, b.ft.counts_per_N) << n;
  EXPECT_EQ(a.ft.counts_per_Nm, b.ft.counts_per_Nm) << n;
  EXPECT_EQ(a.ft.saturation_counts, b.ft.saturation_counts) << n;
  EXPECT_EQ(a.ft.stale_cycles, b.ft.stale_cycles) << n;
}

void expect_same(const drivers::BusLayout& a, const drivers::BusLayout& b) {
  EXPECT_EQ(a.cycle_hz, b.cycle_hz);
  EXPECT_EQ(a.arm_joints, b.arm_joints);
  ASSERT_EQ(a.buses.size(), b.buses.size());
  for (std::size_t i = 0; i < a.buses.size(); ++i) {
    const drivers::BusConfig &x = a.buses[i], &y = b.buses[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.interface, y.interface) << x.name;
    EXPECT_EQ(x.fd, y.fd) << x.name;
    EXPECT_EQ(x.bitrate_bps, y.bitrate_bps) << x.name;
    EXPECT_EQ(x.data_bitrate_bps, y.data_bitrate_bps) << x.name;
    EXPECT_EQ(x.load_limit, y.load_limit) << x.name;
    EXPECT_EQ(x.sync_cob_id, y.sync_cob_id) << x.name;
    EXPECT_EQ(x.nodes, y.nodes) << x.name;
  }
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) expect_same(a.nodes[i], b.nodes[i]);
}

class ShippedVehicle : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedVehicle, LoadsLikeItsFlatCopy) {
  const std::string name = GetParam();
  const vehicle::VehicleConfig split = vehicle::load_vehicle("config/vehicles/" + name + ".toml");
  const vehicle::VehicleConfig flat = vehicle::load_vehicle("tests/apps/data/" + name + "_flat.toml");
  ASSERT_NE(split.doc->get("robot_type"), nullptr) << "the shipped file should name its robot type";
  EXPECT_EQ(flat.doc->get("robot_type"), nullptr);
  expect_same(split, flat);
  const drivers::BusLayout split_can = vehicle::load_vehicle_can(split);
  const drivers::BusLayout flat_can = vehicle::load_vehicle_can(flat);
  expect_same(split_can, flat_can);
  EXPECT_EQ(drivers::format_load_table(drivers::compute_bus_load(split_can)),
            drivers::format_load_table(drivers::compute_bus_load(flat_can)));
}

INSTANTIATE_TEST_SUITE_P(RobotTypes, ShippedVehicle,
                         ::testing::Values("romeo", "juliet", "mercutio", "benvolio"));

}  // namespace
}  // namespace tandem
