#pragma once
// From a bus of the vehicle file to a CanBus the controller can use:
// "canX" opens a SocketCanBus, "sim:<name>" attaches to the simulated bus
// <name>. Either way the receive filters pass exactly the frames the
// controller consumes on that bus (built from the layout). Configuration
// time only.
#include <memory>
#include <string>
#include <vector>

#include "drivers/can/bus_layout.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/sim_bus.hpp"

namespace tandem::drivers {

/// Exact-id filters for every frame the controller receives on `bus`: each
/// drive's TPDOs, EMCY, heartbeat and SDO responses; each F/T sensor's two
/// sample frames.
[[nodiscard]] std::vector<CanFilter> controller_filters(const BusLayout& layout, const BusConfig& bus);

/// An opened bus: `port` is what the cycle uses; `sim` keeps a simulated
/// bus mapped while the port lives.
struct OpenedBus {
  std::unique_ptr<SimBus> sim;
  std::unique_ptr<CanBus> port;
};

/// Opens `bus` for the controller (node name `node_name` on a simulated
/// bus), with controller_filters() and error frames enabled.
/// @throws std::runtime_error if the interface cannot be opened, the
/// simulated bus does not exist, or the interface string is empty.
[[nodiscard]] OpenedBus open_controller_bus(const BusLayout& layout, const BusConfig& bus,
                                            const std::string& node_name = "controller");

}  // namespace tandem::drivers
