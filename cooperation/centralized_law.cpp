#include "cooperation/centralized_law.hpp"

#include <cassert>
#include <string>

#include "cooperation/augmented_object.hpp"
#include "cooperation/cooperation_error.hpp"
#include "cooperation/grasp_transfer.hpp"

namespace tandem::cooperation {

CentralizedLaw::CentralizedLaw(const VirtualLinkage& linkage, const ObjectModel& object,
                               std::span<const Mat3> R_O_G, const TeamGains& gains)
    : linkage_(linkage), object_(object), gains_(gains) {
  if (static_cast<int>(R_O_G.size()) != linkage.grasps()) {
    throw CooperationError("the centralized law needs one grasp orientation per grasp: got " +
                           std::to_string(R_O_G.size()) + " for " + std::to_string(linkage.grasps()) +
                           " grasps");
  }
  check_team_gains(gains);
  for (int i = 0; i < linkage.grasps(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    check_rotation(R_O_G[k], ("grasp " + std::to_string(i) + "'s orientation in the object").c_str());
    frames_[k].r_O_m = linkage.grasp_point(i);
    frames_[k].R_O_G = R_O_G[k];
  }
  no_internal_ = VecInternal::Zero(linkage.internal_size());
}

void CentralizedLaw::update(const TeamTarget& target, std::span<const GraspInput> in,
                            CentralizedOutput& out) const noexcept {
  const int n = linkage_.grasps();
  assert(static_cast<int>(in.size()) == n);
  std::array<ObjectEstimate, kMaxGrasps> seen{};
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    seen[k] = object_from_grasp(frames_[k], in[k].R_W_G, in[k].p_W_G_m, in[k].twist_G);
  }
  out.object = mean_estimate(std::span<const ObjectEstimate>(seen.data(), static_cast<std::size_t>(n)));
  const Mat3& R = out.object.R_W_O;
  const Vec3 omega = out.object.twist_O.head<3>();

  control::TaskState s;
  s.R_world = R;
  s.p_world_m = out.object.p_W_O_m;
  s.xdot = out.object.twist_O;
  out.fstar_O = control::motion_command(target.object, s, gains_.object, &out.pose_error);

  // The grasp points of the estimated object: one rigid body for every robot.
  std::array<Vec3, kMaxGrasps> r{};
  std::array<OperationalTerms, kMaxGrasps> robots{};
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    r[k] = linkage_.grasp_point(i, R);
    robots[k] = in[k].robot;
  }
  const OperationalTerms load = object_.terms(R, omega);
  const auto nn = static_cast<std::size_t>(n);
  out.augmented = augmented_object(load, std::span<const OperationalTerms>(robots.data(), nn),
                                   std::span<const Vec3>(r.data(), nn), omega);
  out.F_O = out.augmented.wrench(out.fstar_O);

  const Vec6 load_wrench = load.wrench(out.fstar_O);
  const VecInternal& w_int = target.w_int_d.size() == no_internal_.size() ? target.w_int_d : no_internal_;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Mat6 G_res = linkage_.resultant_block(i, R);
    out.f_load[k] = G_res * load_wrench;
    out.w_d[k] = linkage_.grasp_wrench(i, R, target.w_c_d, w_int);
    out.f_force[k] = out.w_d[k] + gains_.kf * (out.w_d[k] - (in[k].f_sensed - out.f_load[k]));
    out.F[k] =
        in[k].robot.wrench(acceleration_to_grasp(r[k], omega, out.fstar_O)) + out.f_load[k] + out.f_force[k];
  }
}

}  // namespace tandem::cooperation
