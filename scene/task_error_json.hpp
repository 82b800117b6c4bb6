#pragma once
// TaskErrorStats as JSON, in the units and under the keys both reports use:
// tandem-rt's task report (the controller's own errors) and tandem-sim's
// ground truth (MuJoCo's tool pose and contact force), so the two can be
// compared key by key (tests/integration/scenario_test.py does).
#include <nlohmann/json.hpp>

#include "control/task_error.hpp"

namespace tandem::scene {

/// Adds rms/max_pos_mm, rms/max_ang_deg, force_samples, rms/max_force_err_N
/// and mean_force_N to `j`; the caller names the sample count.
void put_task_errors(const control::TaskErrorStats& s, nlohmann::json& j);

}  // namespace tandem::scene
