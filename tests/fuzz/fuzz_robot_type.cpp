// A robot-type file (config/robot_types/*.toml: model, limits, gains, the
// buses and nodes, written once per type) under a fixed vehicle file, through
// everything tandem-rt reads a vehicle with (tests/fuzz/vehicle_load.hpp).
// Input: the type file's text (corpus: config/robot_types/).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "tests/fuzz/config_sandbox.hpp"
#include "tests/fuzz/vehicle_load.hpp"

namespace {

// config/vehicles/romeo.toml on the fuzzed type: what a vehicle sets itself.
constexpr std::string_view kVehicle = R"(robot_type = "../robot_types/fuzz.toml"
name = "romeo"

[rt]
core = 1
priority = 80

[buses.arm_a]
interface = "sim:romeo_arm_a"

[buses.arm_b]
interface = "sim:romeo_arm_b"

[buses.base]
interface = "sim:romeo_base"
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const tandem::fuzz::ConfigSandbox& box = tandem::fuzz::sandbox();
  static const std::string vehicle = box.write("vehicles/fuzz_on_type.toml", kVehicle);
  (void)box.write("robot_types/fuzz.toml", std::string_view(reinterpret_cast<const char*>(data), size));
  tandem::fuzz::load_vehicle_and_check(vehicle);
  return 0;
}
