#pragma once
// One arm joint drive in cyclic synchronous torque mode: joint units in,
// joint units out; the frames and the state machine are Cia402Node's.
#include "drivers/motor/cia402_node.hpp"
#include "drivers/motor/drive_scaling.hpp"

namespace tandem::drivers {

struct JointFeedback {
  double q_rad = 0.0;
  double dq_rad_s = 0.0;
  double tau_Nm = 0.0;  ///< torque actual if mapped, else 0
  bool has_torque = false;
};

class CstDrive {
 public:
  CstDrive(const Cia402NodeConfig& node, const DriveScaling& scaling) noexcept
      : node_(node), scaling_(scaling) {}
  /// RPDO with the controlword and the joint torque target. RT-safe.
  [[nodiscard]] CanFrame command(double tau_Nm) noexcept;
  /// Last decoded feedback in joint units. RT-safe.
  [[nodiscard]] JointFeedback feedback() const noexcept;
  [[nodiscard]] Cia402Node& node() noexcept { return node_; }
  [[nodiscard]] const Cia402Node& node() const noexcept { return node_; }
  [[nodiscard]] const DriveScaling& scaling() const noexcept { return scaling_; }

 private:
  Cia402Node node_;
  DriveScaling scaling_;
  PdoValues targets_;
};

/// Planar wrench on the base, in the base frame.
struct PlanarWrench {
  double force_x_N = 0.0;
  double force_y_N = 0.0;
  double moment_z_Nm = 0.0;
};

/// Planar odometry of the base in the odometry frame, rates in the base frame.
struct PlanarOdometry {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
  double vx_m_s = 0.0;
  double vy_m_s = 0.0;
  double wz_rad_s = 0.0;
};

/// The holonomic base's drive: one CiA 402 node whose targets are a planar
/// wrench and whose TPDOs carry odometry (object dictionary in docs/can.md).
class BaseDrive {
 public:
  explicit BaseDrive(const Cia402NodeConfig& node) noexcept : node_(node) {}
  [[nodiscard]] CanFrame command(const PlanarWrench& w) noexcept;  ///< RT-safe
  [[nodiscard]] PlanarOdometry odometry() const noexcept;          ///< RT-safe
  [[nodiscard]] Cia402Node& node() noexcept { return node_; }
  [[nodiscard]] const Cia402Node& node() const noexcept { return node_; }

 private:
  Cia402Node node_;
  PdoValues targets_;
};

/// Base object units (docs/can.md): raw <-> SI. RT-safe.
namespace base_units {
inline constexpr double kForcePerCount_N = 0.1;
inline constexpr double kMomentPerCount_Nm = 0.01;
inline constexpr double kPositionPerCount_m = 1e-4;
inline constexpr double kAnglePerCount_rad = 1e-6;
inline constexpr double kVelocityPerCount_m_s = 1e-4;
inline constexpr double kRatePerCount_rad_s = 1e-4;
}  // namespace base_units

/// Default mappings (docs/can.md) for a node id, used when the vehicle file
/// gives none.
[[nodiscard]] Cia402NodeConfig default_cst_drive_config(std::uint8_t node_id,
                                                        bool with_torque_actual) noexcept;
[[nodiscard]] Cia402NodeConfig default_base_drive_config(std::uint8_t node_id) noexcept;

}  // namespace tandem::drivers
