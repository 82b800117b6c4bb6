#pragma once
// Task error over a run, measured the same way by the controller (its own
// estimate) and by the simulator (MuJoCo's ground truth), so the two can be
// compared number for number. The measured window: a wipe's strokes (after
// the press settled), otherwise the reference at rest for >= 0.5 s. RT-safe:
// add() allocates nothing.
#include <cstdint>

#include "control/task_plan.hpp"

namespace tandem::control {

/// Sums over the measured window (wipe: position error in the surface plane).
struct TaskErrorStats {
  std::uint64_t samples = 0;
  double sum_pos2_m2 = 0.0, max_pos_m = 0.0;
  double sum_ang2_rad2 = 0.0, max_ang_rad = 0.0;
  std::uint64_t force_samples = 0;  ///< wipe strokes: normal force vs the desired one
  double sum_force_err2_N2 = 0.0, max_force_err_N = 0.0, sum_force_N = 0.0;

  [[nodiscard]] double rms_pos_m() const noexcept;
  [[nodiscard]] double rms_ang_rad() const noexcept;
  [[nodiscard]] double rms_force_err_N() const noexcept;
  [[nodiscard]] double mean_force_N() const noexcept;
};

class TaskErrorAccumulator {
 public:
  /// The reference has been at rest this long before errors count as "after settling".
  static constexpr double kSettle_s = 0.5;

  /// `plan` must outlive the accumulator; `dt_s` = time between add() calls.
  TaskErrorAccumulator(const TaskPlan& plan, double dt_s) noexcept : plan_(&plan), dt_s_(dt_s) {}

  /// One sample: the step the reference was at, the tool's position error
  /// (world, actual − desired), its orientation error angle, and the wrench's
  /// force on the surface (world; only read in a wipe). Returns whether the
  /// sample was in the measured window.
  bool add(const TaskStep& step, const Vec3& e_pos_world_m, double e_ang_rad, const Vec3& f_world_N) noexcept;

  [[nodiscard]] const TaskErrorStats& stats() const noexcept { return stats_; }

 private:
  const TaskPlan* plan_;
  double dt_s_;
  double rest_s_ = 0.0;  ///< how long the reference has been at rest
  TaskErrorStats stats_;
};

}  // namespace tandem::control
