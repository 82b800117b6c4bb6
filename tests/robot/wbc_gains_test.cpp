// Every gain of the table takes effect in the whole-body controller
// (issue 14): set through WbcController::set_gains, as the loop does once per
// mailbox version. Motion and posture gains change the torque on a state
// with pose, velocity and posture errors; the force gains reach the force
// law's configuration (their effect on the force loop is tested in
// tests/control: force_law and the wrench filter).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "robot/wbc_controller.hpp"
#include "tests/robot/ready_state.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem {
namespace {

using testing::ready_state;

/// Torque of the second cycle: the first starts the hold task at the
/// nominal pose, the second sees the state moved away from it.
std::array<double, shm::kMaxJoints> torque_after_offset(const vehicle::VehicleConfig& v,
                                                        const gains::GainValues& g) {
  robot::WbcController c(v, std::nullopt);
  c.set_gains(gains::to_gains(g));
  robot::RobotState s = ready_state(v);
  (void)c.update(s, 1e-3);
  for (std::size_t i = 0; i < v.n_joints; ++i) {
    s.q_rad[i] += 0.02 * static_cast<double>(i % 3 + 1);
    s.dq_rad_s[i] = 0.05 * static_cast<double>(i % 2 ? 1 : -1);
  }
  EXPECT_EQ(c.prepare(s), 0u);
  const robot::Command cmd = c.update(s, 1e-3);
  EXPECT_EQ(cmd.fault_bits, 0u);
  return cmd.tau_Nm;
}

TEST(WbcGains, EveryGainTakesEffect) {
  const vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/romeo.toml");
  const gains::GainValues base = v.gains;
  const auto tau0 = torque_after_offset(v, base);
  for (std::size_t k = 0; k < gains::kNumGains; ++k) {
    const gains::GainField& f = gains::kGainFields[k];
    gains::GainValues g = base;
    // A change the table allows: half a step (or 20 %) towards the far end.
    const double step = f.max_step > 0 ? 0.5 * f.max_step : 0.2 * (f.max - f.min);
    g[k] = g[k] + step <= f.max ? g[k] + step : g[k] - step;
    ASSERT_NE(g[k], base[k]) << f.name;
    robot::WbcController c(v, std::nullopt);
    c.set_gains(gains::to_gains(g));
    const control::ControllerConfig& law = c.law_config();
    const gains::Gain id = static_cast<gains::Gain>(k);
    if (id == gains::Gain::force_kf) {
      EXPECT_EQ(law.force.kf, g[k]) << f.name;
    } else if (id == gains::Gain::force_kvf_1_s) {
      EXPECT_EQ(law.force.kvf_1_s, g[k]) << f.name;
    } else if (id == gains::Gain::force_ki_1_s) {
      EXPECT_EQ(law.force.ki_1_s, g[k]) << f.name;
    } else if (id == gains::Gain::force_friction_ff) {
      EXPECT_EQ(law.force.friction_ff, g[k]) << f.name;
    } else if (id == gains::Gain::force_filter_Hz) {
      EXPECT_EQ(law.force_filter_hz, g[k]) << f.name;
    } else {
      const auto tau = torque_after_offset(v, g);
      double diff = 0;
      for (std::size_t i = 0; i < tau.size(); ++i) diff = std::max(diff, std::abs(tau[i] - tau0[i]));
      EXPECT_GT(diff, 1e-6) << f.name << " changed the torque by " << diff << " N m";
    }
  }
}

}  // namespace
}  // namespace tandem
