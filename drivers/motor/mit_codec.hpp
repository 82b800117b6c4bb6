#pragma once
// The MIT-mode ("mini-cheetah") actuator protocol on classical CAN, as Ben
// Katz's motor controller firmware and CubeMars AK actuators in MIT mode
// speak it (docs/drives.md "MIT mode"): one 8-byte command frame per cycle
// to the drive's CAN id, packing position (16 bit), velocity, kp, kd and
// feed-forward torque (12 bit each); one reply per frame the drive accepts,
// on the host's id (CAN_MASTER), byte 0 = the drive's id, then position (16
// bit), velocity and torque (12 bit), DLC 6, 7 or 8 by firmware. Values
// map linearly onto the unsigned fields over per-actuator ranges
// (MitRanges, from the vehicle file). Pure functions, RT-safe.
#include <cstdint>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

/// The firmware's float <-> uint ranges at the actuator's output shaft:
/// position, velocity and torque symmetric (±max), kp and kd 0..max.
struct MitRanges {
  double p_max_rad = 12.5;
  double v_max_rad_s = 50.0;
  double kp_max_Nm_rad = 500.0;
  double kd_max_Nms_rad = 5.0;
  double t_max_Nm = 18.0;
};

/// Linear map of x (clamped to [lo, hi]) onto 0 .. 2^bits - 1, truncated
/// toward zero as the firmware does; NaN maps to the middle. A value within
/// 1e-6 of a code below it gets that code, so that a decoded value re-encodes
/// to its own code despite double rounding. bits is clamped to 1..16. RT-safe.
[[nodiscard]] std::uint32_t mit_float_to_uint(double x, double lo, double hi, int bits) noexcept;
/// Inverse: u * (hi - lo) / (2^bits - 1) + lo (u masked to `bits`), kept
/// within [lo, hi] against rounding. RT-safe.
[[nodiscard]] double mit_uint_to_float(std::uint32_t u, double lo, double hi, int bits) noexcept;

struct MitCommand {
  double p_rad = 0.0;
  double v_rad_s = 0.0;
  double kp_Nm_rad = 0.0;
  double kd_Nms_rad = 0.0;
  double t_Nm = 0.0;  ///< feed-forward torque
};

/// The three special frames (data FF FF FF FF FF FF FF xx to the command id).
enum class MitSpecial : std::uint8_t {
  kNone = 0,
  kEnterMotorMode = 0xFC,
  kExitMotorMode = 0xFD,
  kSetZero = 0xFE,
};

struct MitReply {
  std::uint8_t drive_id = 0;  ///< data byte 0
  double p_rad = 0.0;
  double v_rad_s = 0.0;
  double t_Nm = 0.0;     ///< the firmware's torque estimate (CubeMars: "current" x Kt)
  std::uint8_t len = 6;  ///< 6 (Katz mbed), 7 (Katz 2023: + bus voltage), 8 (CubeMars: + temperature, error)
  std::uint8_t extra6 = 0;  ///< byte 6 if len >= 7: bus voltage code (7) or temperature in deg C (8)
  std::uint8_t error = 0;   ///< byte 7 if len == 8: CubeMars error code, 0 = none
};

/// Command frame to drive `id` (11-bit, DLC 8, classical). Values are
/// clamped into the ranges first, so a field never overflows into its
/// neighbour; NaN kp/kd encode as 0. A command that would pack as a special
/// frame (every field at its top) gets p one code lower. RT-safe.
[[nodiscard]] CanFrame encode_mit_command(std::uint8_t id, const MitRanges& r, const MitCommand& c) noexcept;
/// The drive end's decode of a command frame (DLC 8, not a special frame):
/// false for anything else, `out` untouched. RT-safe.
[[nodiscard]] bool decode_mit_command(const CanFrame& f, const MitRanges& r, MitCommand& out) noexcept;
/// A special frame to drive `id`; kNone gives an empty (DLC 0) frame. RT-safe.
[[nodiscard]] CanFrame encode_mit_special(std::uint8_t id, MitSpecial s) noexcept;
/// Which special frame `f` is (classical 11-bit, not error, DLC 8, bytes
/// 0..6 = FF, byte 7 = FC/FD/FE), else kNone. RT-safe.
[[nodiscard]] MitSpecial mit_special(const CanFrame& f) noexcept;
/// The drive end's reply (id = host_id, DLC reply.len clamped to 6..8). RT-safe.
[[nodiscard]] CanFrame encode_mit_reply(std::uint8_t host_id, const MitRanges& r,
                                        const MitReply& reply) noexcept;
/// Decodes a reply: any classical 11-bit frame of DLC 6..8 (byte 0 = the
/// drive's id, whatever the frame's id: the caller filters on it); false
/// for anything else (FD, extended, error, shorter), `out` untouched. RT-safe.
[[nodiscard]] bool decode_mit_reply(const CanFrame& f, const MitRanges& r, MitReply& out) noexcept;

}  // namespace tandem::drivers
