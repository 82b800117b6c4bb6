#pragma once
// The moteus (mjbots) register protocol on CAN-FD (docs/drives.md
// "moteus"): a frame is a sequence of subframes that write and read
// registers; the 29-bit arbitration id carries the source id (bits 14..8),
// the destination servo id (bits 6..0) and the reply-request bit (0x8000).
// tandem uses one frame per drive and cycle: write mode (10 = position with
// kp and kd scale 0 and the feed-forward torque: pure torque; or 0 = stop),
// the watchdog timeout (0x027), and read mode, position, velocity, torque
// and fault. Integers and floats little-endian; trailing bytes padded with
// 0x50 (NOP) to a valid FD length. Pure functions, RT-safe.
#include <cstdint>

#include "drivers/can/frame.hpp"

namespace tandem::drivers {

namespace moteus_reg {
inline constexpr std::uint16_t kMode = 0x000;
inline constexpr std::uint16_t kPosition = 0x001;
inline constexpr std::uint16_t kVelocity = 0x002;
inline constexpr std::uint16_t kTorque = 0x003;
inline constexpr std::uint16_t kFault = 0x00F;
inline constexpr std::uint16_t kCommandPosition = 0x020;
inline constexpr std::uint16_t kCommandVelocity = 0x021;
inline constexpr std::uint16_t kFeedforwardTorque = 0x022;
inline constexpr std::uint16_t kKpScale = 0x023;
inline constexpr std::uint16_t kKdScale = 0x024;
inline constexpr std::uint16_t kMaxTorque = 0x025;
inline constexpr std::uint16_t kWatchdogTimeout = 0x027;
}  // namespace moteus_reg

/// Values of register 0x000 (registers.md).
namespace moteus_mode {
inline constexpr std::uint8_t kStopped = 0;
inline constexpr std::uint8_t kFault = 1;
inline constexpr std::uint8_t kPreparingFirst = 2;  ///< 2, 3, 4: preparing to operate
inline constexpr std::uint8_t kPreparingLast = 4;
inline constexpr std::uint8_t kPosition = 10;
inline constexpr std::uint8_t kTimeout = 11;  ///< the watchdog expired in position mode (latched)
inline constexpr std::uint8_t kZeroVelocity = 12;
inline constexpr std::uint8_t kBrake = 15;
}  // namespace moteus_mode

/// Arbitration id host `source` -> servo `dest` (prefix 0), reply bit 0x8000 if `reply`.
[[nodiscard]] constexpr std::uint32_t moteus_request_id(std::uint8_t source, std::uint8_t dest,
                                                        bool reply) noexcept {
  return (reply ? 0x8000U : 0U) | (std::uint32_t{source} & 0x7FU) << 8 | (std::uint32_t{dest} & 0x7FU);
}
/// Arbitration id of servo `servo`'s reply to host `source`.
[[nodiscard]] constexpr std::uint32_t moteus_reply_id(std::uint8_t servo, std::uint8_t source) noexcept {
  return (std::uint32_t{servo} & 0x7FU) << 8 | (std::uint32_t{source} & 0x7FU);
}

/// tandem's per-cycle command. run = false writes mode 0 (stop: bridge off,
/// and it clears a latched fault or timeout); then no torque is written.
struct MoteusCommand {
  bool run = false;
  double ff_torque_Nm = 0.0;  ///< output shaft; sent as int16 (0.01 N m, saturated at +-327.67)
  double watchdog_s = 0.1;    ///< register 0x027 (int16, 1 ms); NaN = no timeout (never sent by tandem)
  bool query = true;          ///< read mode, position, velocity, torque, fault (and ask for a reply)
};

/// What a reply carried; `has` bits say which registers were in it.
struct MoteusState {
  enum : std::uint8_t { kHasMode = 1, kHasPosition = 2, kHasVelocity = 4, kHasTorque = 8, kHasFault = 16 };
  std::uint8_t has = 0;
  std::uint8_t mode = 0;
  std::uint8_t fault = 0;
  double position_rev = 0.0;  ///< output shaft, revolutions
  double velocity_rev_s = 0.0;
  double torque_Nm = 0.0;
};

/// The command frame: extended id, FD with BRS, padded with 0x50. Mode
/// int8, then (run) ff torque, kp scale 0, kd scale 0 and the watchdog as
/// int16 (8 bytes less than floats: the bus-load proof); a non-finite ff
/// torque is sent as 0. The query reads mode and
/// fault as int8, position, velocity and torque as float. RT-safe.
[[nodiscard]] CanFrame encode_moteus_command(std::uint8_t source, std::uint8_t dest,
                                             const MoteusCommand& c) noexcept;
/// Decodes a reply frame's subframes (reply int8/int16/int32/float, any
/// register order, NOP padding; registers other than the five above are
/// skipped, scaled as registers.md maps each type). Servo id from the
/// frame id into `servo`; false if the frame is not a well-formed reply
/// from a servo to `source` (an error frame, a malformed subframe, a value
/// past the payload, no reply subframe; write and read error subframes are
/// skipped and do not count as replies). The id's bit 7 must be clear too;
/// prefix bits 28..16 are not checked. A value that is NaN, the integer NaN
/// code or infinite leaves its `has` bit clear; a mode or fault that is no
/// integer in 0..127 reads as 127. `servo` and `out` are written only when
/// it returns true. RT-safe.
[[nodiscard]] bool decode_moteus_reply(const CanFrame& f, std::uint8_t source, std::uint8_t& servo,
                                       MoteusState& out) noexcept;

/// The drive end's view of one request (tests and tandem-sim): which
/// registers it wrote, with what, and whether it asked for a reply with
/// reads of the five registers.
struct MoteusRequest {
  std::uint8_t source = 0, dest = 0;
  bool reply = false;
  bool writes_mode = false;
  std::uint8_t mode = 0;
  bool writes_ff_torque = false;
  double ff_torque_Nm = 0.0;
  double kp_scale = 1.0, kd_scale = 1.0;  ///< 1.0 when not written (the per-frame defaults)
  bool writes_watchdog = false;
  double watchdog_s = 0.0;  ///< written value (0 = the servo's default_timeout_s, NaN = none)
  std::uint8_t reads = 0;   ///< MoteusState::kHas* bits of the registers it reads
};
/// Decodes a request frame's write and read subframes; false if malformed
/// (a reply or error subframe, a value past the payload) or not a request id
/// (an error frame, id bit 7 set). Written values that are NaN, the integer
/// NaN code or infinite read as NaN; a written mode that is no integer in
/// 0..127 reads as 127. `out` is written only when it returns true. RT-safe.
[[nodiscard]] bool decode_moteus_request(const CanFrame& f, MoteusRequest& out) noexcept;
/// The drive end's reply to `source` with the registers `s.has` names
/// (mode and fault int8, so 0..127; position, velocity, torque float, three
/// in one subframe when all are present). s.has == 0 gives an empty frame,
/// which decode_moteus_reply refuses. RT-safe.
[[nodiscard]] CanFrame encode_moteus_reply(std::uint8_t servo, std::uint8_t source,
                                           const MoteusState& s) noexcept;

}  // namespace tandem::drivers
