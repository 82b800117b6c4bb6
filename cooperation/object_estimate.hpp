#pragma once
// The object's state as one robot infers it from its own grasp (THEORY.md
// 7.6): with a rigid grasp the object frame O is fixed in the grasp frame
// G_i, so W_T_O = W_T_Gi · Gi_T_O and the object's twist is T_i⁻¹ of the
// grasp's. Nothing of another robot is needed. The centralized baseline
// (7.5) averages these inferences over every grasp instead.
#include <span>

#include "cooperation/types.hpp"

namespace tandem::cooperation {

/// Where grasp i holds the object: its point r_i⁰ = O_p_Gi and the grasp
/// frame's orientation O_R_Gi, both in the object frame (constant).
struct GraspFrame {
  Vec3 r_O_m = Vec3::Zero();
  Mat3 R_O_G = Mat3::Identity();
};

/// The object's pose and twist, world frame (twist [ω; v_O] at O).
struct ObjectEstimate {
  Mat3 R_W_O = Mat3::Identity();
  Vec3 p_W_O_m = Vec3::Zero();
  Vec6 twist_O = Vec6::Zero();
  Vec3 r_m = Vec3::Zero();  ///< r_i = G_i − O in W (m), of the grasp it was inferred from
};

/// The object as seen from grasp `g`: W_R_O = W_R_G O_R_Gᵀ, r_i = W_R_O r_i⁰,
/// p_O = p_G − r_i, twist_O = T_i⁻¹ twist_G. RT-safe.
/// @param R_W_G, p_W_G_m  the grasp frame in W (the robot's operational frame)
/// @param twist_G         its twist [ω; v_G] (W)
[[nodiscard]] ObjectEstimate object_from_grasp(const GraspFrame& g, const Mat3& R_W_G, const Vec3& p_W_G_m,
                                               const Vec6& twist_G) noexcept;

/// The grasp frame of an object at `object` (its pose): the inverse of
/// object_from_grasp for the pose (R_W_G, p_W_G). RT-safe.
void grasp_from_object(const GraspFrame& g, const ObjectEstimate& object, Mat3& R_W_G,
                       Vec3& p_W_G_m) noexcept;

/// The mean of several inferences of one object (the centralized
/// estimator): positions and twists averaged, orientations by the
/// normalised sum of their sign-aligned quaternions (exact for equal
/// inputs, the chordal mean to first order for close ones). `r_m` of the
/// result is zero. RT-safe; `estimates` must not be empty.
[[nodiscard]] ObjectEstimate mean_estimate(std::span<const ObjectEstimate> estimates) noexcept;

}  // namespace tandem::cooperation
