// The wrist F/T sensor's decoder (FtSensor, drivers/ft_sensor/ft_codec.hpp)
// with any configuration the vehicle file accepts, on frames A and B (and
// others) in any order, content and length, between cycle ends and tares.
// Checked: it takes exactly the non-error frames with its two ids; two
// sensors fed the same frames with different bytes past the payload length
// agree (nothing beyond it is read); the sample is always finite; right after
// a tare it reads zero; it is stale exactly when no complete sample arrived
// in the last stale_cycles cycles (or none yet).
// Input: [channel width u8] [cob id A u16] [cob id B u16] [counts_per_N f64]
//        [counts_per_Nm f64] [saturation u32] [stale cycles u16]
//        then records [op u8 (formats.hpp)] (+ a frame record, tests/fuzz/can_input.hpp).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "drivers/ft_sensor/ft_codec.hpp"
#include "tests/fuzz/can_input.hpp"
#include "tests/fuzz/formats.hpp"

namespace {

using namespace tandem::drivers;
using namespace tandem::fuzz;

FtSensorConfig read_config(FuzzInput& in) {
  FtSensorConfig c;
  c.channel_bytes = (in.u8() & 1U) != 0 ? 4 : 2;  // validate_layout: 16 or 32 bits
  c.cob_id_a = 1U + in.u16() % 0x7FFU;
  c.cob_id_b = 1U + in.u16() % 0x7FFU;
  if (c.cob_id_b == c.cob_id_a) c.cob_id_b = c.cob_id_a % 0x7FFU + 1U;  // validate_layout: distinct ids
  c.counts_per_N = in_range(in.f64(), 1e-6, 1e9, 50.0);
  c.counts_per_Nm = in_range(in.f64(), 1e-6, 1e9, 1000.0);
  c.saturation_counts = static_cast<std::int32_t>(1U + in.u32() % 2147483647U);
  c.stale_cycles = 1U + in.u16() % 1000U;
  return c;
}

bool same(const FtSample& a, const FtSample& b) {
  return a.force_sensor_N == b.force_sensor_N && a.torque_sensor_Nm == b.torque_sensor_Nm &&
         a.stale == b.stale && a.saturated == b.saturated && a.fault == b.fault && a.sequence == b.sequence;
}

void check_sample(const FtSample& s) {
  for (std::size_t i = 0; i < 3; ++i)
    FUZZ_CHECK(std::isfinite(s.force_sensor_N[i]) && std::isfinite(s.torque_sensor_Nm[i]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const FtSensorConfig config = read_config(in);
  FtSensor sensor(config);
  FtSensor twin(config);  // fed the same frames with other bytes past the payload
  const std::array<std::uint32_t, 3> ids{config.cob_id_a, config.cob_id_b, config.cob_id_command};

  bool any_sample = false;
  std::uint32_t cycles_without = 0;
  sensor.begin_cycle();
  twin.begin_cycle();
  while (!in.empty()) {
    switch (in.u8() % kFtOps) {
      case kFtFrame:
      case kFtFrameToo: {
        const CanFrame f = tandem::fuzz::read_frame(in, ids, 0x00);
        const bool mine = sensor.on_frame(f);
        FUZZ_CHECK(mine == (!f.error && (f.id == config.cob_id_a || f.id == config.cob_id_b)));
        FUZZ_CHECK(twin.on_frame(tandem::fuzz::repoisoned(f, 0xFF)) == mine);
        FUZZ_CHECK(sensor.fresh() == twin.fresh());
        break;
      }
      case kFtCycle:
        if (sensor.fresh()) {
          any_sample = true;
          cycles_without = 0;
        } else if (cycles_without < 0xFFFFFFFFU) {
          ++cycles_without;
        }
        sensor.end_cycle();
        twin.end_cycle();
        FUZZ_CHECK(sensor.sample().stale == (!any_sample || cycles_without >= config.stale_cycles));
        sensor.begin_cycle();
        twin.begin_cycle();
        break;
      case kFtTare: {
        sensor.tare();
        twin.tare();
        const FtSample s = sensor.sample();
        for (std::size_t i = 0; i < 3; ++i)
          FUZZ_CHECK(s.force_sensor_N[i] == 0.0 && s.torque_sensor_Nm[i] == 0.0);
        break;
      }
      default:
        break;
    }
    const FtSample s = sensor.sample();
    check_sample(s);
    FUZZ_CHECK(same(s, twin.sample()));
  }
  return 0;
}
