// Issue 17: the arm's posture |q_arm - q_arm,nom| and the task's m_min reach
// the telemetry sample and the task metrics every cycle, and leaving the
// vehicle's posture band (THEORY.md 6.3) raises the warning bit and counts
// an exit, once per excursion; coming back clears the bit.
#include <gtest/gtest.h>

#include <cmath>

#include "robot/wbc_controller.hpp"
#include "tests/robot/ready_state.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem {
namespace {

using testing::ready_state;

shm::TelemetrySample cycle(robot::WbcController& c, const robot::RobotState& s) {
  (void)c.prepare(s);
  (void)c.update(s, 1e-3);
  shm::TelemetrySample x{};
  c.fill_telemetry(x);
  return x;
}

TEST(WbcTelemetry, PostureAndEffectiveMassEveryCycleAndTheBandWarning) {
  vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/romeo.toml");
  v.limits.posture_band_rad = 0.2;
  robot::WbcController c(v, std::nullopt);
  robot::RobotState s = ready_state(v);
  shm::TelemetrySample x = cycle(c, s);
  EXPECT_NEAR(x.posture_error_rad, 0.0, 1e-12);
  EXPECT_GT(x.m_min_1_kg, 0.0);
  EXPECT_EQ(x.warning_bits & shm::kWarnPostureOutOfBand, 0u);

  // Two arm joints 0.15 rad off: 0.212 rad, beyond the 0.2 rad band.
  s.q_rad[4] += 0.15;
  s.q_rad[5] -= 0.15;
  x = cycle(c, s);
  EXPECT_NEAR(x.posture_error_rad, std::hypot(0.15, 0.15), 1e-9);
  EXPECT_NE(x.warning_bits & shm::kWarnPostureOutOfBand, 0u);
  (void)cycle(c, s);  // still out: the same excursion
  EXPECT_EQ(c.posture_exits(), 1u);
  EXPECT_NEAR(c.max_posture_rad(), std::hypot(0.15, 0.15), 1e-9);

  // Back inside: the bit clears; out again: a second exit.
  s.q_rad[5] += 0.15;
  x = cycle(c, s);
  EXPECT_EQ(x.warning_bits & shm::kWarnPostureOutOfBand, 0u);
  s.q_rad[6] += 0.3;
  (void)cycle(c, s);
  EXPECT_EQ(c.posture_exits(), 2u);
  const robot::TaskMetrics& m = c.metrics();
  EXPECT_EQ(m.posture_exits, 2u);
  EXPECT_EQ(m.posture_out_cycles, 3u);
  EXPECT_GT(m.min_m_min_1_kg, 0.0);
  EXPECT_LE(m.min_m_min_1_kg, x.m_min_1_kg);
}

}  // namespace
}  // namespace tandem
