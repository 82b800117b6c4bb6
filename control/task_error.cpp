#include "control/task_error.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::control {
namespace {

double rms(double sum2, std::uint64_t n) noexcept {
  return n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
}

}  // namespace

double TaskErrorStats::rms_pos_m() const noexcept {
  return rms(sum_pos2_m2, samples);
}
double TaskErrorStats::rms_ang_rad() const noexcept {
  return rms(sum_ang2_rad2, samples);
}
double TaskErrorStats::rms_force_err_N() const noexcept {
  return rms(sum_force_err2_N2, force_samples);
}
double TaskErrorStats::mean_force_N() const noexcept {
  return force_samples ? sum_force_N / static_cast<double>(force_samples) : 0.0;
}

bool TaskErrorAccumulator::add(const TaskStep& step, const Vec3& e_pos_world_m, double e_ang_rad,
                               const Vec3& f_world_N) noexcept {
  bool in_window = false;
  double e_pos = e_pos_world_m.norm();
  if (plan_->has_force()) {
    const WipeSpec& wipe = plan_->spec().wipe;
    const Vec3& n = wipe.push_dir;
    in_window = step.phase == TaskPhase::kWipe;
    e_pos = (e_pos_world_m - e_pos_world_m.dot(n) * n).norm();
    if (in_window) {
      const double f_n = f_world_N.dot(n);
      const double err = f_n - wipe.force_N;
      ++stats_.force_samples;
      stats_.sum_force_err2_N2 += err * err;
      stats_.max_force_err_N = std::max(stats_.max_force_err_N, std::abs(err));
      stats_.sum_force_N += f_n;
    }
  } else {
    // A hold segment: the reference is exactly at rest (up to rounding).
    const bool at_rest = step.target.xdot.norm() < 1e-9 && step.target.xddot.norm() < 1e-9;
    rest_s_ = at_rest ? rest_s_ + dt_s_ : 0.0;
    in_window = rest_s_ >= kSettle_s;
  }
  if (!in_window) return false;
  ++stats_.samples;
  stats_.sum_pos2_m2 += e_pos * e_pos;
  stats_.max_pos_m = std::max(stats_.max_pos_m, e_pos);
  stats_.sum_ang2_rad2 += e_ang_rad * e_ang_rad;
  stats_.max_ang_rad = std::max(stats_.max_ang_rad, e_ang_rad);
  return true;
}

}  // namespace tandem::control
