#pragma once
// ODrive CANSimple (firmware 0.6, ODrive Pro / S1; docs/drives.md
// "ODrive"): 11-bit ids node_id << 5 | cmd_id, little-endian payloads, DLC
// 8 as ODrive's own generated code sends them. tandem sets torque control
// with passthrough input once, requests closed-loop control (or idle),
// streams Set_Input_Torque every cycle, and reads the drive's cyclic
// messages: encoder estimates and torques every cycle, the heartbeat (axis
// error, axis state) at its own rate. Pure functions, RT-safe.
#include <cstdint>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

namespace odrive_cmd {
inline constexpr std::uint8_t kGetVersion = 0x00;  ///< 0.6 only; reserved here
inline constexpr std::uint8_t kHeartbeat = 0x01;
inline constexpr std::uint8_t kEstop = 0x02;
inline constexpr std::uint8_t kGetError = 0x03;
inline constexpr std::uint8_t kSetAxisState = 0x07;
inline constexpr std::uint8_t kEncoderEstimates = 0x09;
inline constexpr std::uint8_t kSetControllerMode = 0x0B;
inline constexpr std::uint8_t kSetInputTorque = 0x0E;
inline constexpr std::uint8_t kClearErrors = 0x18;
inline constexpr std::uint8_t kTorques = 0x1C;  ///< 0.6 Get_Torques (0.5: Get_ADC_Voltage, not supported)
}  // namespace odrive_cmd

namespace odrive_axis_state {
inline constexpr std::uint8_t kUndefined = 0;
inline constexpr std::uint8_t kIdle = 1;
inline constexpr std::uint8_t kClosedLoop = 8;
}  // namespace odrive_axis_state

namespace odrive_error {  ///< 0.6 ODriveError bits (odrive_enums.h)
inline constexpr std::uint32_t kWatchdogTimerExpired = 0x01000000;
inline constexpr std::uint32_t kEstopRequested = 0x02000000;
}  // namespace odrive_error

inline constexpr std::uint8_t kOdriveControlTorque = 1;     ///< control mode TORQUE_CONTROL
inline constexpr std::uint8_t kOdriveInputPassthrough = 1;  ///< input mode PASSTHROUGH

[[nodiscard]] constexpr std::uint32_t odrive_id(std::uint8_t node, std::uint8_t cmd) noexcept {
  return (std::uint32_t{node} & 0x3FU) << 5 | (std::uint32_t{cmd} & 0x1FU);
}

/// Host -> drive frames (DLC 8, unused bytes 0). RT-safe.
[[nodiscard]] CanFrame encode_odrive_set_axis_state(std::uint8_t node, std::uint32_t state) noexcept;
[[nodiscard]] CanFrame encode_odrive_set_controller_mode(std::uint8_t node, std::uint32_t control_mode,
                                                         std::uint32_t input_mode) noexcept;
[[nodiscard]] CanFrame encode_odrive_set_input_torque(std::uint8_t node, double torque_Nm) noexcept;
[[nodiscard]] CanFrame encode_odrive_clear_errors(std::uint8_t node) noexcept;

struct OdriveHeartbeat {
  std::uint32_t axis_error = 0;  ///< active ODriveError bits
  std::uint8_t axis_state = 0;
  std::uint8_t procedure_result = 0;
  bool trajectory_done = false;
};
struct OdriveEncoderEstimates {
  double pos_rev = 0.0;  ///< motor side (the drive's own output), revolutions
  double vel_rev_s = 0.0;
};
struct OdriveTorques {
  double target_Nm = 0.0;
  double estimate_Nm = 0.0;
};

/// Get_Error (0x03, 0.6): the errors still present and the one that caused
/// the last disarm (kept until cleared); 0.6 ODriveError bits both.
struct OdriveError {
  std::uint32_t active_errors = 0;
  std::uint32_t disarm_reason = 0;
};
[[nodiscard]] bool decode_odrive_error(const CanFrame& f, OdriveError& out) noexcept;
[[nodiscard]] CanFrame encode_odrive_error(std::uint8_t node, const OdriveError& e) noexcept;

/// Which node and command a frame carries (11-bit, not error); false otherwise. RT-safe.
[[nodiscard]] bool odrive_split_id(const CanFrame& f, std::uint8_t& node, std::uint8_t& cmd) noexcept;
/// Drive -> host decoders: false unless the frame is that command, DLC >= 8
/// (heartbeat: >= 7 bytes carry what is read; tandem asks 8), and every
/// float finite. RT-safe.
[[nodiscard]] bool decode_odrive_heartbeat(const CanFrame& f, OdriveHeartbeat& out) noexcept;
[[nodiscard]] bool decode_odrive_encoder_estimates(const CanFrame& f, OdriveEncoderEstimates& out) noexcept;
[[nodiscard]] bool decode_odrive_torques(const CanFrame& f, OdriveTorques& out) noexcept;
/// Drive -> host encoders (the drive end in tandem-sim and the tests). RT-safe.
[[nodiscard]] CanFrame encode_odrive_heartbeat(std::uint8_t node, const OdriveHeartbeat& h) noexcept;
[[nodiscard]] CanFrame encode_odrive_encoder_estimates(std::uint8_t node,
                                                       const OdriveEncoderEstimates& e) noexcept;
[[nodiscard]] CanFrame encode_odrive_torques(std::uint8_t node, const OdriveTorques& t) noexcept;
/// The drive end's decode of host -> drive frames: false unless that command, DLC >= needed. RT-safe.
[[nodiscard]] bool decode_odrive_set_axis_state(const CanFrame& f, std::uint32_t& state) noexcept;
[[nodiscard]] bool decode_odrive_set_controller_mode(const CanFrame& f, std::uint32_t& control_mode,
                                                     std::uint32_t& input_mode) noexcept;
[[nodiscard]] bool decode_odrive_set_input_torque(const CanFrame& f, double& torque_Nm) noexcept;

}  // namespace tandem::drivers
