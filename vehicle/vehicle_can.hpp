#pragma once
// The [buses] and [nodes] sections of the vehicle file -> drivers::BusLayout,
// and the start-up bus-load check. Field tables are declared once in
// vehicle_can.cpp (vehicle_can_schema::markdown() documents them); every
// problem is reported as `file:line: field: reason (allowed: ...)`.
//
//   [buses.arm_a]                       [nodes.j1]
//   interface = "can0"                  type = "cia402_cst"
//   fd = true                           node_id = 1
//   bitrate = 1000000                   gear_ratio = 62.6   (+ counts_per_rev, ...)
//   data_bitrate = 5000000              rpdo = { cob_id = 0x201, fd = true,
//   nodes = ["j1", "j2", "j3"]                   map = ["controlword", "target_torque"] }
//                                       tpdo = [{ cob_id = 0x181, fd = true, map = [...] }]
//
// A map entry is an object name (packed after the previous one) or
// "name@byte" for an explicit byte offset.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "drivers/can/bus_layout.hpp"
#include "drivers/can/bus_load.hpp"
#include "drivers/motor/cst_drive.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::vehicle {

/// Parses and checks [buses]/[nodes] of `doc` (the layout is validated with
/// drivers::validate_layout too). `cycle_hz` is the control rate,
/// `arm_joints` the joints of the vehicle's arm (arm drives move 1..it).
/// @throws ConfigError listing every problem, each with its line.
[[nodiscard]] drivers::BusLayout parse_vehicle_can(const toml::table& doc, const std::string& file,
                                                   double cycle_hz, int arm_joints);

/// parse_vehicle_can() for a loaded vehicle file, at its control rate, and
/// the vehicle's drive set (drivers::validate_drive_set).
/// @throws ConfigError as parse_vehicle_can, or for a missing or extra drive.
[[nodiscard]] drivers::BusLayout load_vehicle_can(const VehicleConfig& vehicle);

/// set_instance_name() for the buses too: a simulated bus named after the
/// vehicle, "sim:<old name>_<bus>", becomes "sim:<name>_<bus>", so two
/// instances never share a simulated bus; real interfaces stay as they are.
/// @throws ConfigError for an invalid name.
void set_instance_name(VehicleConfig& vehicle, drivers::BusLayout& layout, const std::string& name);

/// Start-up refusal: @throws ConfigError with the per-bus, per-node table if
/// any bus's worst-case load is above its limit.
void require_bus_load_within_limits(const drivers::BusLayout& layout, const std::string& file);

namespace vehicle_can_schema {
/// Markdown of the bus, PDO and node field tables.
[[nodiscard]] std::string markdown();
}  // namespace vehicle_can_schema

}  // namespace tandem::vehicle
