#include "cooperation/grasp_law.hpp"

#include <cmath>
#include <string>

#include "cooperation/cooperation_error.hpp"
#include "cooperation/grasp_transfer.hpp"

namespace tandem::cooperation {

void check_team_gains(const TeamGains& g) {
  const auto bad_vec = [](const Vec6& v) { return !v.allFinite() || (v.array() < 0.0).any(); };
  if (bad_vec(g.object.kp_1_s2)) throw CooperationError("object motion gain K_p must be finite and >= 0");
  if (bad_vec(g.object.kv_1_s)) throw CooperationError("object motion gain K_v must be finite and >= 0");
  if (!(g.object.max_ang_accel_rad_s2 > 0.0) || !(g.object.max_lin_accel_m_s2 > 0.0) ||
      !std::isfinite(g.object.max_ang_accel_rad_s2) || !std::isfinite(g.object.max_lin_accel_m_s2)) {
    throw CooperationError("object motion saturations must be finite and > 0");
  }
  if (!std::isfinite(g.kf) || g.kf < 0.0) {
    throw CooperationError("grasp force gain K_f must be finite and >= 0, got " + std::to_string(g.kf));
  }
}

void check_rotation(const Mat3& R, const char* what) {
  if (!R.allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > 1e-9 || R.determinant() < 0.0) {
    throw CooperationError(std::string(what) + " is not a rotation matrix (RᵀR = I, det R = +1)");
  }
}

GraspLaw::GraspLaw(const VirtualLinkage& linkage, const ObjectModel& object, int grasp, const Mat3& R_O_G,
                   const TeamGains& gains, const ShareOptions& options)
    : share_(linkage, object, grasp, options), gains_(gains) {
  check_rotation(R_O_G, ("grasp " + std::to_string(grasp) + "'s orientation in the object").c_str());
  check_team_gains(gains);
  frame_.r_O_m = linkage.grasp_point(grasp);
  frame_.R_O_G = R_O_G;
  no_internal_ = VecInternal::Zero(linkage.internal_size());
}

void GraspLaw::update(const TeamTarget& target, const GraspInput& in, GraspCommand& out) const noexcept {
  out.object = object_from_grasp(frame_, in.R_W_G, in.p_W_G_m, in.twist_G);
  control::TaskState s;
  s.R_world = out.object.R_W_O;
  s.p_world_m = out.object.p_W_O_m;
  s.xdot = out.object.twist_O;
  out.fstar_O = control::motion_command(target.object, s, gains_.object, &out.pose_error);
  const VecInternal& w_int = target.w_int_d.size() == no_internal_.size()
                                 ? target.w_int_d
                                 : no_internal_;  // never a wrong-sized product
  share_.update(out.object.R_W_O, out.object.twist_O.head<3>(), in.robot, out.fstar_O, target.w_c_d, w_int,
                out.share);
  // The sensed wrench holds the robot's share of the object's load as well
  // as the contact and internal forces: the loop compares only the latter.
  out.f_force = out.share.f_d + gains_.kf * (out.share.f_d - (in.f_sensed - out.share.f_load));
  out.f = out.share.f_motion + out.f_force;
  out.xdot_G_d = twist_to_grasp(out.object.r_m, target.object.xdot);
  out.xddot_G_d = acceleration_to_grasp(out.object.r_m, target.object.xdot.head<3>(), target.object.xddot);
}

}  // namespace tandem::cooperation
