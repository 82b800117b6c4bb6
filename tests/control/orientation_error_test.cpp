#include "control/orientation_error.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace tandem::control {
namespace {

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// THEORY.md 10 test 21: e_ω(R_d, R) = θu for θ < π - 1e-3, and R_d = exp(ê) R.
TEST(OrientationError, AxisAngleIsExactLog) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi - 1e-3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d R = random_rotation(rng);
    const Eigen::Vector3d u = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double theta = angle(rng);
    const Eigen::Matrix3d R_d = Eigen::AngleAxisd(theta, u).toRotationMatrix() * R;
    const Eigen::Vector3d e = orientation_error(R_d, R);
    EXPECT_LT((e - theta * u).norm(), 1e-10) << "theta=" << theta;
    const Eigen::Matrix3d R_back = Eigen::AngleAxisd(e.norm(), e.normalized()).toRotationMatrix() * R;
    EXPECT_LT((R_back - R_d).norm(), 1e-10);
  }
}

TEST(OrientationError, SmallAnglesAndIdentity) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT(orientation_error(R, R).norm(), 1e-15);
  const Eigen::Matrix3d R_d = Eigen::AngleAxisd(1e-11, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  EXPECT_NEAR(orientation_error(R_d, R).z(), 1e-11, 1e-16);
}

TEST(OrientationError, KhatibFormIsSinThetaU) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(0.0, std::numbers::pi);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R = random_rotation(rng);
    const Eigen::Vector3d u = Eigen::Vector3d::Random().normalized();
    const double theta = angle(rng);
    const Eigen::Matrix3d R_d = Eigen::AngleAxisd(theta, u).toRotationMatrix() * R;
    const Eigen::Vector3d e = orientation_error(R_d, R, OrientationErrorForm::kKhatib);
    EXPECT_LT((e - std::sin(theta) * u).norm(), 1e-12);
  }
}

TEST(OrientationError, TakesTheShortestWay) {
  // A 270° rotation about z is a -90° one.
  const Eigen::Matrix3d R_d =
      Eigen::AngleAxisd(1.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d e = orientation_error(R_d, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(e.z(), -0.5 * std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace tandem::control
