#pragma once
// The state the robot tests start from: the vehicle at its nominal posture,
// drives up, a fresh F/T sample.
#include <cstdint>

#include "robot/robot_io.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::testing {

inline robot::RobotState ready_state(const vehicle::VehicleConfig& v) {
  robot::RobotState s;
  s.n_joints = static_cast<std::uint32_t>(v.n_joints);
  for (std::size_t i = 0; i < v.n_joints; ++i) s.q_rad[i] = v.robot.q_nominal[i];
  s.ready = true;
  s.wrench_valid = true;
  return s;
}

}  // namespace tandem::testing
