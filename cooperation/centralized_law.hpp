#pragma once
// The centralized structure of THEORY.md 7.5 ([K88], [WK93]; [K96] fig. 2):
// one controller that sees every robot's state, the baseline the
// decentralized law is measured against. The object state is the mean of
// the robots' inferences (mean_estimate); then, for every robot i,
//
//   f*_O = ẍ_O,d + K_v (ẋ_O,d − ẋ_O) + K_p e(x_O,d, x_O)
//   F_O  = Λ_⊕ f*_O + μ_⊕ + p_⊕                         (reported)
//   w_d  = G⁻¹ [w_c,d; w_int,d]
//   F_i  = Λ_i (T_i f*_O + ζ_i) + μ_i + p_i + G_res,i (Λ_L f*_O + μ_L + p_L)
//          + w_d,i + K_f (w_d,i − (f_s,i − f_load,i))
//
// With states that agree with the rigid grasps this is, robot for robot,
// what the decentralized GraspLaw (linkage share) computes: THEORY.md 10,
// test 24.
#include <array>
#include <span>

#include "cooperation/grasp_law.hpp"
#include "cooperation/object_model.hpp"
#include "cooperation/virtual_linkage.hpp"

namespace tandem::cooperation {

/// One cycle of the centralized law.
struct CentralizedOutput {
  ObjectEstimate object;           ///< the mean of the grasps' inferences
  Vec6 fstar_O = Vec6::Zero();     ///< f*_O
  Vec6 pose_error = Vec6::Zero();  ///< e(x_O,d, x_O) at O
  OperationalTerms augmented;      ///< Λ_⊕, μ_⊕, p_⊕ at O
  Vec6 F_O = Vec6::Zero();         ///< Λ_⊕ f*_O + μ_⊕ + p_⊕
  /// Per robot: f_load,i, w_d,i, the force term and F_i (the task wrench at G_i).
  std::array<Vec6, kMaxGrasps> f_load{};
  std::array<Vec6, kMaxGrasps> w_d{};
  std::array<Vec6, kMaxGrasps> f_force{};
  std::array<Vec6, kMaxGrasps> F{};
};

class CentralizedLaw {
 public:
  /// @param R_O_G  every grasp frame's orientation in the object frame
  ///               (linkage.grasps() entries)
  /// @throws CooperationError: a count that is not the linkage's, a
  ///         non-rotation, bad gains
  CentralizedLaw(const VirtualLinkage& linkage, const ObjectModel& object, std::span<const Mat3> R_O_G,
                 const TeamGains& gains);

  [[nodiscard]] int grasps() const noexcept { return linkage_.grasps(); }
  [[nodiscard]] const GraspFrame& frame(int i) const noexcept { return frames_[static_cast<std::size_t>(i)]; }

  /// One cycle; `in` has one entry per grasp, in grasp order. A
  /// `target.w_int_d` of another size asks for no internal force. RT-safe.
  void update(const TeamTarget& target, std::span<const GraspInput> in,
              CentralizedOutput& out) const noexcept;

 private:
  VirtualLinkage linkage_;
  ObjectModel object_;
  std::array<GraspFrame, kMaxGrasps> frames_{};
  TeamGains gains_;
  VecInternal no_internal_;
};

}  // namespace tandem::cooperation
