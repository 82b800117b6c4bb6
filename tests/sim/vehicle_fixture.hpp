#pragma once
// The romeo-like vehicle shared by the in-process closed-loop tests: model
// and plant options from THEORY 8, controller gains from THEORY 4.1/6.1.
#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "control/whole_body_controller.hpp"
#include "dynamics/model.hpp"

namespace tandem::testing {

inline const char* const kVehicleUrdf = "config/robots/xr4000_puma560.urdf";
/// THEORY 8.3 reflected armature; the base has none.
inline const std::vector<double> kArmature{0.0, 0.0, 0.0, 0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941};

inline dynamics::VecX vec9(std::initializer_list<double> v) {
  dynamics::VecX x(9);
  int i = 0;
  for (double e : v) x(i++) = e;
  return x;
}

inline control::ControllerConfig vehicle_controller_config(const dynamics::Model& model) {
  control::ControllerConfig c;
  c.q_nominal = vec9({0, 0, 0, 0, std::numbers::pi / 4, -std::numbers::pi, 0, std::numbers::pi / 4, 0});
  // THEORY 6.1 defaults: arm 25/10, base x/y damping 4, yaw 1/2.
  c.posture_kp = vec9({0, 0, 1, 25, 25, 25, 25, 25, 25});
  c.posture_kv = vec9({4, 4, 2, 10, 10, 10, 10, 10, 10});
  c.limits.q_min = Eigen::VectorXd(9);
  c.limits.q_max = Eigen::VectorXd(9);
  for (int i = 0; i < 9; ++i) {
    c.limits.q_min(i) = std::max(model.q_min[static_cast<std::size_t>(i)], -50.0);
    c.limits.q_max(i) = std::min(model.q_max[static_cast<std::size_t>(i)], 50.0);
  }
  c.limits.qd_max = vec9({1, 1, 1.5, 3, 3, 3, 5, 5, 5});
  c.limits.tau_max = vec9({300, 300, 100, 97.6, 186.4, 89.4, 24.2, 20.1, 21.3});
  c.ee = model.frame("tool");
  c.sensor = model.frame("ft_sensor");
  c.wrist = model.frame("link6");
  // The plant's sensor measures between the flange and the sensor body, so
  // everything beyond it is the sensor body (0.35 kg, COM -0.015 m) plus the
  // tool (0.2 kg, COM +0.05 m): 0.55 kg at +0.00864 m on the sensor z axis.
  c.tool_mass_kg = 0.55;
  c.tool_com_sensor_m = {0.0, 0.0, (0.35 * -0.015 + 0.2 * 0.05) / 0.55};
  return c;
}

}  // namespace tandem::testing
