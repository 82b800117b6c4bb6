#pragma once
// What the task achieved, at exit: the numbers scripts/demo prints and the
// scenario tests check (issue 7 thresholds), as text and as JSON.
#include <nlohmann/json.hpp>
#include <string>

#include "robot/can_robot_bus.hpp"
#include "robot/wbc_controller.hpp"

namespace tandem::robot {

[[nodiscard]] nlohmann::json task_json(const std::string& scene, const WbcController& ctl,
                                       const CanIoStats& can);
[[nodiscard]] std::string task_summary(const nlohmann::json& task);

}  // namespace tandem::robot
