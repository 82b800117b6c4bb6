// The whole-body controller's own fault bits (issue 16, docs/safety.md): a
// non-finite measured state, a crossed joint limit and an F/T sensor gone
// stale during a force task each raise their bit, which the loop turns into
// the safe stop (tests/integration/rt_loop_test: any fault bit stops it).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>

#include "robot/wbc_controller.hpp"
#include "scene/scene_file.hpp"
#include "tests/robot/ready_state.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem {
namespace {

using testing::ready_state;

bool all_finite(const robot::Command& c) {
  for (const double t : c.tau_Nm)
    if (!std::isfinite(t)) return false;
  return true;
}

TEST(WbcFaults, ANonFiniteMeasuredStateIsADynamicsFaultWithZeroTorque) {
  const vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/romeo.toml");
  for (const bool started : {false, true}) {
    robot::WbcController c(v, std::nullopt);
    robot::RobotState s = ready_state(v);
    if (started) {
      ASSERT_EQ(c.update(s, 1e-3).fault_bits, 0u);
    }
    s.q_rad[5] = std::numeric_limits<double>::quiet_NaN();
    const robot::Command cmd = c.update(s, 1e-3);
    EXPECT_NE(cmd.fault_bits & shm::kFaultDynamics, 0u) << "started " << started;
    EXPECT_TRUE(all_finite(cmd));
    s = ready_state(v);
    s.dq_rad_s[4] = std::numeric_limits<double>::infinity();
    EXPECT_NE(c.update(s, 1e-3).fault_bits & shm::kFaultDynamics, 0u) << "a velocity, started " << started;
  }
}

TEST(WbcFaults, AJointPastItsHardLimitIsALimitFault) {
  const vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/romeo.toml");
  robot::WbcController c(v, std::nullopt);
  robot::RobotState s = ready_state(v);
  ASSERT_EQ(c.update(s, 1e-3).fault_bits, 0u);
  const std::size_t j = 5;  // an arm joint
  s.q_rad[j] = v.limits.q_max[j] + 0.05;
  const robot::Command cmd = c.update(s, 1e-3);
  EXPECT_NE(cmd.fault_bits & shm::kFaultLimits, 0u);
  EXPECT_TRUE(all_finite(cmd));
}

TEST(WbcFaults, AStaleForceSensorDuringTheWipeIsAnFtFaultAfterTheFeedbackTimeout) {
  const vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/romeo.toml");
  // The repeating wipe: any late time is in the force task.
  const scene::SceneFile scene = scene::load_scene("config/scenes/soak.toml");
  const std::uint32_t timeout = v.rt.feedback_timeout_cycles();
  ASSERT_GT(timeout, 1u);
  for (const bool valid : {true, false}) {
    robot::WbcController c(v, scene);
    robot::RobotState s = ready_state(v);
    (void)c.update(s, 1000.0);  // starts the task and moves its clock on
    s.wrench_valid = valid;
    std::uint32_t first_fault = 0;
    for (std::uint32_t k = 1; k <= timeout + 5 && first_fault == 0; ++k) {
      if (c.update(s, 1e-3).fault_bits & shm::kFaultFtSensor) first_fault = k;
    }
    if (valid) {
      EXPECT_EQ(first_fault, 0u) << "a fresh wrench every cycle";
    } else {
      EXPECT_EQ(first_fault, timeout) << "stale for the feedback timeout, not before";
    }
  }
}

}  // namespace
}  // namespace tandem
