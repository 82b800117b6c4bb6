#pragma once
// A received or sent frame in words, by the vehicle's node names and each
// node's protocol (CiA 402 PDOs, heartbeats and EMCY, the F/T sensor, MIT
// mode, moteus, ODrive CANSimple): what `tandem-canbus dump --vehicle`
// prints after each candump line. Tools only (allocates).
#include <string>

#include "drivers/can/bus_layout.hpp"
#include "drivers/can/frame.hpp"

namespace tandem::drivers {

/// E.g. "j3 mit reply p=0.412 rad v=-0.012 rad/s t=1.23 N m", "SYNC",
/// "j1 moteus command mode=10 torque=1.50 N m watchdog=0.100 s"; "" when
/// no node of `bus` explains the frame.
[[nodiscard]] std::string describe_frame(const BusLayout& layout, const BusConfig& bus, const CanFrame& f);

}  // namespace tandem::drivers
