#pragma once
// The drive end of a quasi-direct-drive actuator (MIT mode, moteus, ODrive;
// docs/drives.md "What is simulated"), for tandem-sim and the tests: takes
// the controller's frames, keeps the protocol's state machine and its own
// watchdog, applies the commanded torque within its limit, and answers with
// the plant's state. Replies are made at answer(), after the plant's step
// (as the CiA 402 drives answer SYNC): a real drive answers its command at
// once, with the state then, so on the vehicle the feedback is up to one
// period older than in simulation. Not simulated: thermal limits, cogging,
// current loops, encoder wrap beyond the MIT ranges, calibration.
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/frame.hpp"
#include "drivers/motor/qdd_drive.hpp"

namespace tandem::drivers {

class SimulatedQddDrive {
 public:
  explicit SimulatedQddDrive(const QddConfig& c) noexcept : config_(c) {}

  /// One frame from the bus, at plant time `now_ns`; true if it was this
  /// drive's. Its replies are owed until answer(). RT-safe.
  bool on_frame(const CanFrame& f, std::int64_t now_ns) noexcept;
  /// The replies owed and the cyclic messages due at plant time `now_ns`
  /// (MIT: one per frame taken; moteus: one per request with the reply
  /// bit; ODrive: encoder estimates and torques, the heartbeat at its
  /// rate). Returns how many it wrote (at most out.size()). RT-safe.
  std::size_t answer(std::int64_t now_ns, std::span<CanFrame> out) noexcept;
  /// The plant's joint state (joint units) for the replies and the drive's own law. RT-safe.
  void set_state(double q_joint_rad, double dq_joint_rad_s) noexcept {
    q_joint_rad_ = q_joint_rad;
    dq_joint_rad_s_ = dq_joint_rad_s;
  }
  /// The joint torque the drive applies at the current state (0 when off). RT-safe.
  [[nodiscard]] double torque_joint_Nm() const noexcept;
  /// The power stage applies the commanded torque (the plant brakes the joint otherwise).
  [[nodiscard]] bool torque_enabled() const noexcept;
  /// The drive's own watchdog at plant time `now_ns` (call after each
  /// step): true once, when it fires (MIT: commands zeroed; moteus: mode
  /// 11; ODrive: watchdog error, idle). RT-safe.
  [[nodiscard]] bool watchdog(std::int64_t now_ns) noexcept;
  /// A drive fault (tests): MIT error byte, moteus mode 1 with this fault
  /// code, ODrive axis error bits, idle. RT-safe.
  void raise_fault(std::uint32_t code) noexcept;
  [[nodiscard]] const QddConfig& config() const noexcept { return config_; }
  /// The moteus watchdog timeout last written (0 = the servo's default), for reports.
  [[nodiscard]] double moteus_watchdog_s() const noexcept { return moteus_watchdog_s_; }
  /// The protocol state as its frames would report it (tests).
  [[nodiscard]] QddState state() const noexcept;

  static constexpr double kMoteusDefaultTimeout_s = 0.1;  ///< servo.default_timeout_s as shipped

 private:
  bool on_mit(const CanFrame& f, std::int64_t now_ns) noexcept;
  bool on_moteus(const CanFrame& f) noexcept;
  bool on_odrive(const CanFrame& f) noexcept;
  [[nodiscard]] double actuator_torque_Nm() const noexcept;

  QddConfig config_;
  double q_joint_rad_ = 0.0, dq_joint_rad_s_ = 0.0;
  std::int64_t last_command_ns_ = -1;  ///< plant time of the last frame that feeds the watchdog
  std::uint8_t replies_owed_ = 0;
  // MIT
  bool mit_motor_mode_ = false;
  MitCommand mit_cmd_;
  std::uint8_t mit_error_ = 0;
  bool mit_timed_out_ = false;  ///< its CAN timeout zeroed the commands (motor mode stays)
  // moteus
  std::uint8_t moteus_mode_ = 0;
  std::uint8_t moteus_fault_ = 0;
  std::uint8_t moteus_preparing_ = 0;  ///< commands left in "preparing" after stopped
  double moteus_ff_Nm_ = 0.0;
  double moteus_watchdog_s_ = 0.0;
  std::uint8_t moteus_reply_to_ = 0;  ///< source id of the last request that asked for a reply
  // ODrive
  std::uint8_t odrive_state_ = 1;  ///< IDLE
  std::uint32_t odrive_error_ = 0;
  bool odrive_torque_mode_ = false;
  double odrive_input_Nm_ = 0.0;
  std::int64_t next_heartbeat_ns_ = 0;
};

}  // namespace tandem::drivers
