#pragma once
// What every robot of a team is given before the motion (THEORY.md 7.6,
// "what each robot must know"): the desired object state at this instant,
// the desired resultant contact wrench and internal components, and the
// gains of the object motion and of the grasp force loop. A trajectory
// evaluated on each robot's own clock produces the target; nothing of it
// is exchanged while the team moves.
#include "control/op_space_law.hpp"
#include "cooperation/types.hpp"

namespace tandem::cooperation {

/// The team's command for one instant (world frame, at O).
struct TeamTarget {
  /// x_O,d, ẋ_O,d, ẍ_O,d of the object frame O.
  control::TaskTarget object;
  /// w_c,d: desired resultant contact wrench at O (zero for a free carry).
  Vec6 w_c_d = Vec6::Zero();
  /// w_int,d: desired internal components (object frame, 6N − 6, in the
  /// order of VirtualLinkage::internal_name(); e.g. a squeeze is t_12 < 0).
  VecInternal w_int_d = VecInternal::Zero(0);
};

/// Gains of the cooperative laws.
struct TeamGains {
  /// K_p, K_v of the object motion, f*_O (and its saturation).
  control::MotionGains object;
  /// K_f,i of the grasp force loop, dimensionless. THEORY.md 7.6: a rigid
  /// grasp is damped only by the object's K_v, so K_f < 0.21 for K_v = 40
  /// s⁻¹ and a 30 Hz filter; default 0.1.
  double kf = 0.1;
};

/// One robot's own quantities at its grasp G_i, world-aligned, angular first.
struct GraspInput {
  /// Λ_i, μ_i, p_i of the robot at its grasp point (its operational point).
  OperationalTerms robot;
  /// Its operational (grasp) frame in W, and its twist [ω; v_G].
  Mat3 R_W_G = Mat3::Identity();
  Vec3 p_W_G_m = Vec3::Zero();
  Vec6 twist_G = Vec6::Zero();
  /// f_s,i: the wrench the robot applies to the object at G_i (from its own
  /// F/T sensor, filtered, gravity of the tool removed, world-aligned).
  Vec6 f_sensed = Vec6::Zero();
};

}  // namespace tandem::cooperation
