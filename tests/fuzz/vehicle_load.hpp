#pragma once
// What tandem-rt does with a vehicle file before its RT thread starts
// (apps/tandem-rt/main.cpp): load_vehicle, load_vehicle_can and the bus-load
// check. A tandem::Error (the loaders' ConfigError) is the expected end for
// a bad file; any other exception escapes and is a finding. A file that
// loads must be one tandem-rt can run: a valid name and joint count, a
// positive period, a bus layout without issues, every bus within its limit.
#include <cmath>
#include <string>

#include "drivers/can/bus_layout.hpp"
#include "drivers/can/bus_load.hpp"
#include "error/error.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::fuzz {

inline void load_vehicle_and_check(const std::string& path) {
  try {
    const vehicle::VehicleConfig v = vehicle::load_vehicle(path);
    FUZZ_CHECK(vehicle::valid_vehicle_name(v.name));
    FUZZ_CHECK(v.n_joints >= vehicle::kMinJoints && v.n_joints <= vehicle::kMaxJoints);
    FUZZ_CHECK(v.rt.period_ns > 0);
    const drivers::BusLayout layout = vehicle::load_vehicle_can(v);
    FUZZ_CHECK(drivers::validate_layout(layout).empty() && drivers::validate_drive_set(layout).empty());
    vehicle::require_bus_load_within_limits(layout, v.file);
    for (const drivers::BusLoad& b : drivers::compute_bus_load(layout))
      FUZZ_CHECK(std::isfinite(b.load()) && b.ok());
  } catch (const Error&) {
    // refused with a report: what a bad file must get
  }
}

}  // namespace tandem::fuzz
