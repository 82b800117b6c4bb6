#include "scene/task_error_json.hpp"

#include <numbers>

namespace tandem::scene {

void put_task_errors(const control::TaskErrorStats& s, nlohmann::json& j) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  j["rms_pos_mm"] = s.rms_pos_m() * 1e3;
  j["max_pos_mm"] = s.max_pos_m * 1e3;
  j["rms_ang_deg"] = s.rms_ang_rad() * kDeg;
  j["max_ang_deg"] = s.max_ang_rad * kDeg;
  j["force_samples"] = s.force_samples;
  j["rms_force_err_N"] = s.rms_force_err_N();
  j["max_force_err_N"] = s.max_force_err_N;
  j["mean_force_N"] = s.mean_force_N();
}

}  // namespace tandem::scene
