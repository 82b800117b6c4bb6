#pragma once
// The decentralized per-grasp law of THEORY.md 7.6 ([K96] section 3.3,
// fig. 3): robot i computes its grasp wrench f_i from its own state, its own
// sensed wrench, the object model, the grasp geometry and the team target
// only.
//
//   object from its own grasp:  x_O,i, ẋ_O,i           (object_from_grasp)
//   f*_O,i = ẍ_O,d + K_v (ẋ_O,d − ẋ_O,i) + K_p e(x_O,d, x_O,i)
//   f_motion,i = Λ_g,i (T_i f*_O,i + ζ_i) + μ_g,i + p_g,i      (DecentralizedShare)
//   f_force,i  = f_d,i + K_f (f_d,i − (f_s,i − f_load,i))
//   f_i = f_motion,i + f_force,i
//
// The robot's controller then applies Γ_i = J_iᵀ f_i + N_iᵀ Γ₀,i with its
// own vehicle/arm coordination (section 6), exactly as for a single task.
#include "cooperation/decentralized_share.hpp"
#include "cooperation/object_estimate.hpp"
#include "cooperation/team_target.hpp"

namespace tandem::cooperation {

/// One cycle of robot i's law, everything world-aligned at G_i unless named.
struct GraspCommand {
  ObjectEstimate object;           ///< the object as this robot infers it
  Vec6 fstar_O = Vec6::Zero();     ///< f*_O,i
  Vec6 pose_error = Vec6::Zero();  ///< e(x_O,d, x_O,i) = [e_ω; e_p] at O
  ShareOutput share;               ///< Λ_g,i, μ_g,i, p_g,i, f_motion,i, f_load,i, f_d,i
  Vec6 f_force = Vec6::Zero();     ///< f_force,i
  Vec6 f = Vec6::Zero();           ///< f_i = f_motion,i + f_force,i, the task wrench at G_i
  /// The grasp's desired twist and acceleration, T_i ẋ_O,d and T_i ẍ_O,d + ζ_i(ω_d):
  /// what the vehicle's base feed-forward follows (THEORY.md 6.1).
  Vec6 xdot_G_d = Vec6::Zero();
  Vec6 xddot_G_d = Vec6::Zero();
};

/// Robot i's law. Built before the motion (it copies the model and the
/// linkage); update() is what each control cycle calls.
class GraspLaw {
 public:
  /// @param grasp  i, 0 ≤ i < linkage.grasps()
  /// @param R_O_G  the orientation of grasp i's frame in the object frame
  /// @throws CooperationError as DecentralizedShare, a non-finite or
  ///         non-rotation R_O_G, non-finite or negative gains
  GraspLaw(const VirtualLinkage& linkage, const ObjectModel& object, int grasp, const Mat3& R_O_G,
           const TeamGains& gains, const ShareOptions& options = {});

  [[nodiscard]] const GraspFrame& frame() const noexcept { return frame_; }
  [[nodiscard]] const DecentralizedShare& share() const noexcept { return share_; }
  [[nodiscard]] const TeamGains& gains() const noexcept { return gains_; }

  /// One cycle. A `target.w_int_d` without linkage.internal_size() entries
  /// (a default TeamTarget's is empty) asks for no internal force. RT-safe.
  void update(const TeamTarget& target, const GraspInput& in, GraspCommand& out) const noexcept;

 private:
  DecentralizedShare share_;
  GraspFrame frame_;
  TeamGains gains_;
  VecInternal no_internal_;  ///< zero, linkage.internal_size() entries
};

/// Checks a team's gains (finite, K_p, K_v, K_f ≥ 0, saturations > 0).
/// @throws CooperationError naming the gain.
void check_team_gains(const TeamGains& gains);

/// Checks that R is a rotation (RᵀR = I within 1e-9, det +1).
/// @throws CooperationError naming `what`.
void check_rotation(const Mat3& R, const char* what);

}  // namespace tandem::cooperation
