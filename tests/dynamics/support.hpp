#pragma once
// Shared helpers of the dynamics tests: robot files, random states (THEORY.md 10).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "dynamics/model.hpp"
#include "dynamics/spatial/types.hpp"

namespace tandem::dynamics::testing {

inline std::string robot_path(const std::string& file) {
  return std::string(TANDEM_SOURCE_DIR) + "/config/robots/" + file;
}

/// THEORY.md 8.3 reflected rotor inertias of the PUMA joints 1..6 (kg m²).
inline const std::vector<double> kPumaArmature = {0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941};

/// Armature vector for a model: THEORY 8.3 values for the arm joints (the last 6), 0 for the base.
inline std::vector<double> theory_armature(int n) {
  std::vector<double> a(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < 6 && i < n; ++i)
    a[static_cast<std::size_t>(n - 6 + i)] = kPumaArmature[static_cast<std::size_t>(i)];
  return a;
}

/// Random states: q uniform within the limits (base translation within ±5 m,
/// continuous joints within ±π), q̇ ~ U(-1, 1), q̈ ~ U(-5, 5).
class StateSampler {
 public:
  StateSampler(const Model& model, unsigned seed) : model_(model), rng_(seed) {}
  Eigen::VectorXd q() {
    Eigen::VectorXd x(model_.n);
    for (int i = 0; i < model_.n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      double lo = std::max(model_.q_min[k], -5.0), hi = std::min(model_.q_max[k], 5.0);
      if (model_.type[k] == JointType::kRevolute) {
        lo = std::max(model_.q_min[k], -M_PI);
        hi = std::min(model_.q_max[k], M_PI);
        if (std::isfinite(model_.q_min[k])) lo = model_.q_min[k], hi = model_.q_max[k];
      }
      x[i] = std::uniform_real_distribution<double>(lo, hi)(rng_);
    }
    return x;
  }
  Eigen::VectorXd uniform(double a) {
    Eigen::VectorXd x(model_.n);
    for (int i = 0; i < model_.n; ++i) x[i] = std::uniform_real_distribution<double>(-a, a)(rng_);
    return x;
  }
  Eigen::VectorXd qd() { return uniform(1.0); }
  Eigen::VectorXd qdd() { return uniform(5.0); }
  std::mt19937& rng() { return rng_; }

 private:
  const Model& model_;
  std::mt19937 rng_;
};

/// rel(a, b) = max|a - b| / max(1, max|b|) (THEORY.md 10).
template <typename A, typename B>
double rel(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

}  // namespace tandem::dynamics::testing
