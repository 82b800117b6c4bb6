#pragma once
// Shared helpers of the dynamics tests: robot files, random states (THEORY.md 10).
#include <Eigen/Geometry>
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

/// prefix + i, built by append: GCC 12 -O3 warns (-Wrestrict, bug 105329)
/// about `"literal" + std::string`.
inline std::string indexed(const char* prefix, int i) {
  std::string s(prefix);
  s.append(std::to_string(i));
  return s;
}

/// A generic serial chain of n revolute joints with tilted axes (none along
/// z exactly, so no special-cased joint transform), random link offsets and
/// inertias; the same chain for the same (n, seed). Tip link "l<n>";
/// chain_tip() is the operational frame (off the last joint's axis).
/// `cap_kg`: ModelOptions::effective_mass_cap_kg (0: the default).
inline Model generic_chain(int n, unsigned seed, double cap_kg = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ModelBuilder builder(indexed("generic chain ", n), "l0");
  for (int i = 1; i <= n; ++i) {
    Transform T;
    T.p = Vec3(0.05 * u(rng), 0.05 * u(rng), 0.2 + 0.1 * u(rng));
    const Vec3 tilt = Vec3(u(rng), u(rng), u(rng)).normalized();
    T.R = Eigen::AngleAxisd(0.4 * u(rng), tilt).toRotationMatrix();
    // Axes cycling through z, x, y, each tilted: never exactly a unit axis,
    // and no chain degenerate by having every axis near one direction.
    const Vec3 axis = (Vec3::Unit((i + 1) % 3) + 0.4 * Vec3(u(rng), u(rng), u(rng))).normalized();
    const double m = 3.0 + 2.0 * u(rng);
    const Vec3 com(0.02 * u(rng), 0.02 * u(rng), 0.1 + 0.05 * u(rng));
    const Mat3 I_com = Vec3(0.02 + 0.01 * u(rng), 0.02 + 0.01 * u(rng), 0.01).asDiagonal();
    builder.add_joint(indexed("j", i), JointType::kRevolute, indexed("l", i - 1), indexed("l", i), T, axis,
                      -M_PI, M_PI, Inertia::from_com(m, com, I_com));
  }
  ModelOptions options;
  options.effective_mass_cap_kg = cap_kg;
  return std::move(builder).finish(options);
}

/// The operational frame of generic_chain(): on link l<n>, off the last
/// axis so that the last joint moves the point too.
inline OpFrame chain_tip(const Model& chain, int n) {
  return chain.frame(indexed("l", n), Vec3(0.05, 0.0, 0.15));
}

/// rel(a, b) = max|a - b| / max(1, max|b|) (THEORY.md 10).
template <typename A, typename B>
double rel(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

}  // namespace tandem::dynamics::testing
