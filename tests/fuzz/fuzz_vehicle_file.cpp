// A vehicle file (config/vehicles/*.toml) through everything tandem-rt reads
// it with before the RT thread starts (tests/fuzz/vehicle_load.hpp), read on
// top of a shipped robot-type file like the shipped vehicles are.
// Input: the file's text (corpus: config/vehicles/).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tests/fuzz/config_sandbox.hpp"
#include "tests/fuzz/vehicle_load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tandem::fuzz::load_vehicle_and_check(tandem::fuzz::sandbox().write("vehicles/fuzz.toml", text));
  return 0;
}
