#include "drivers/motor/cst_drive.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::drivers {
namespace {
std::int64_t to_counts(double v, double per_count) noexcept {
  if (!std::isfinite(v)) return 0;
  // Clamped before llround: beyond int64 (or +inf from a huge finite v) it
  // returns LLONG_MIN, which the PDO encoder saturated to full force the
  // other way (found by fuzz_base_drive). The encoder saturates to the
  // object's range from here.
  return static_cast<std::int64_t>(std::llround(std::clamp(v / per_count, -1e15, 1e15)));
}
}  // namespace

CanFrame CstDrive::command(double tau_Nm) noexcept {
  targets_[PdoObject::kTargetTorque] = target_torque_permille(scaling_, tau_Nm);
  return node_.encode_command(targets_);
}

JointFeedback CstDrive::feedback() const noexcept {
  const PdoValues& v = node_.feedback();
  JointFeedback out;
  out.q_rad = joint_position_rad(scaling_, v[PdoObject::kPositionActual]);
  out.dq_rad_s = joint_velocity_rad_s(scaling_, v[PdoObject::kVelocityActual]);
  out.has_torque = v.has(PdoObject::kTorqueActual);
  out.tau_Nm = out.has_torque ? joint_torque_Nm(scaling_, v[PdoObject::kTorqueActual]) : 0.0;
  return out;
}

CanFrame BaseDrive::command(const PlanarWrench& w) noexcept {
  using namespace base_units;
  targets_[PdoObject::kBaseForceX] = to_counts(w.force_x_N, kForcePerCount_N);
  targets_[PdoObject::kBaseForceY] = to_counts(w.force_y_N, kForcePerCount_N);
  targets_[PdoObject::kBaseMomentZ] = to_counts(w.moment_z_Nm, kMomentPerCount_Nm);
  return node_.encode_command(targets_);
}

PlanarOdometry BaseDrive::odometry() const noexcept {
  using namespace base_units;
  const PdoValues& v = node_.feedback();
  PlanarOdometry o;
  o.x_m = static_cast<double>(v[PdoObject::kBaseX]) * kPositionPerCount_m;
  o.y_m = static_cast<double>(v[PdoObject::kBaseY]) * kPositionPerCount_m;
  o.theta_rad = static_cast<double>(v[PdoObject::kBaseTheta]) * kAnglePerCount_rad;
  o.vx_m_s = static_cast<double>(v[PdoObject::kBaseVx]) * kVelocityPerCount_m_s;
  o.vy_m_s = static_cast<double>(v[PdoObject::kBaseVy]) * kVelocityPerCount_m_s;
  o.wz_rad_s = static_cast<double>(v[PdoObject::kBaseWz]) * kRatePerCount_rad_s;
  return o;
}

Cia402NodeConfig default_cst_drive_config(std::uint8_t node_id, bool with_torque_actual) noexcept {
  Cia402NodeConfig c;
  c.node_id = node_id;
  c.rpdo.cob_id = kRpdo1Base + node_id;
  (void)c.rpdo.append(PdoObject::kControlword);
  (void)c.rpdo.append(PdoObject::kTargetTorque);
  c.tpdo[0].cob_id = kTpdo1Base + node_id;
  (void)c.tpdo[0].append(PdoObject::kStatusword);
  (void)c.tpdo[0].append(PdoObject::kPositionActual);
  c.tpdo[1].cob_id = kTpdo1Base + 0x100 + node_id;  // TPDO2
  (void)c.tpdo[1].append(PdoObject::kVelocityActual);
  if (with_torque_actual) (void)c.tpdo[1].append(PdoObject::kTorqueActual);
  c.tpdo_count = 2;
  return c;
}

Cia402NodeConfig default_base_drive_config(std::uint8_t node_id) noexcept {
  Cia402NodeConfig c;
  c.node_id = node_id;
  c.rpdo.cob_id = kRpdo1Base + node_id;
  for (auto o :
       {PdoObject::kControlword, PdoObject::kBaseForceX, PdoObject::kBaseForceY, PdoObject::kBaseMomentZ}) {
    (void)c.rpdo.append(o);
  }
  c.tpdo[0].cob_id = kTpdo1Base + node_id;
  (void)c.tpdo[0].append(PdoObject::kBaseX);
  (void)c.tpdo[0].append(PdoObject::kBaseY);
  c.tpdo[1].cob_id = kTpdo1Base + 0x100 + node_id;
  (void)c.tpdo[1].append(PdoObject::kStatusword);
  (void)c.tpdo[1].append(PdoObject::kBaseTheta);
  c.tpdo[2].cob_id = kTpdo1Base + 0x200 + node_id;
  (void)c.tpdo[2].append(PdoObject::kBaseVx);
  (void)c.tpdo[2].append(PdoObject::kBaseVy);
  (void)c.tpdo[2].append(PdoObject::kBaseWz);
  c.tpdo_count = 3;
  return c;
}

}  // namespace tandem::drivers
