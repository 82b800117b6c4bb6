#pragma once
// One arm joint on a quasi-direct-drive actuator with its own small CAN
// protocol (docs/drives.md): MIT mode, moteus or ODrive CANSimple, chosen
// per node in the vehicle file. The controller's side of it, with the same
// surface CanRobotBus uses of a CiA 402 drive: frames in, feedback in joint
// units, the drive's power state and faults, one cycle's command frames out.
// The joint turns 1/gear_ratio of the actuator's output (a belt or gear
// after the actuator); torques scale by gear_ratio the other way.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/frame.hpp"
#include "drivers/motor/cst_drive.hpp"
#include "drivers/motor/mit_codec.hpp"

namespace tandem::drivers {

enum class QddProtocol : std::uint8_t { kMit, kMoteus, kOdrive };
[[nodiscard]] const char* to_string(QddProtocol p) noexcept;  ///< "mit", "moteus", "odrive"

/// The drive's power stage as its own frames tell it.
enum class QddState : std::uint8_t {
  kUnknown,   ///< nothing heard yet
  kDisabled,  ///< no torque: MIT after exit-motor-mode, moteus stopped or faulted, ODrive idle
  kEnabling,  ///< asked to enable, not confirmed yet (moteus preparing, ODrive calibrating)
  kEnabled,   ///< applies the commanded torque
  kOther,     ///< a mode tandem never commands (moteus timeout/brake/zero velocity, ODrive other states)
};
[[nodiscard]] const char* to_string(QddState s) noexcept;

struct QddConfig {
  QddProtocol protocol = QddProtocol::kMit;
  std::uint8_t id = 1;       ///< MIT CAN id, moteus servo id, ODrive node id
  std::uint8_t host_id = 0;  ///< MIT CAN_MASTER (the id of every reply), moteus source id
  double gear_ratio = 1.0;   ///< actuator output turns per joint turn
  /// The actuator output torque the command is clamped to (and, simulated,
  /// the drive's own limit).
  double torque_limit_Nm = 18.0;
  MitRanges mit;                   ///< MIT only: the firmware's value ranges
  std::uint8_t mit_reply_len = 8;  ///< MIT, simulated drive: 6, 7 or 8 (the decoder takes any)
  /// MIT only: kd sent with every command (joint damping in the drive, at
  /// 40 kHz, about v_des = 0); 0 = pure torque. N m s/rad at the actuator.
  double mit_kd_Nms_rad = 0.0;
  /// The drive's own watchdog: moteus register 0x027 in every command; MIT
  /// CAN_TIMEOUT and ODrive axis.config.watchdog_timeout are set in the
  /// drive's flash (not over these protocols): this is the value the
  /// simulated drive uses and docs/drives.md asks to flash.
  double watchdog_s = 0.1;
  /// The joint has a holding brake that engages whenever its drive applies
  /// no torque (tandem does not command it). Simulated: it holds the joint;
  /// without one the joint is free once the torque is off.
  bool brake = false;
  std::uint32_t heartbeat_ms = 10;                 ///< ODrive: heartbeat_msg_rate_ms (simulated drive)
  std::int64_t heartbeat_timeout_ns = 50'000'000;  ///< ODrive: consumer time; 0 = not monitored
};

/// Frames a QDD drive sends per cycle: one (ODrive: the torque, or a mode
/// or state request in its place).
inline constexpr std::size_t kQddMaxFramesPerCycle = 1;

/// An identifier the controller takes frames from the drive on: the
/// receive filters (bus_open.cpp) and CanRobotBus's routing share this list.
struct QddRxId {
  std::uint32_t id = 0;
  bool extended = false;
};
/// MIT: the host id (every drive's replies); moteus: the reply id, as an
/// 11-bit id when it fits and as a 29-bit one; ODrive: heartbeat, encoder
/// estimates, torques, Get_Error. Returns how many of `out` it filled (<= 4).
std::size_t qdd_rx_ids(const QddConfig& c, std::span<QddRxId> out) noexcept;

/// One frame kind of the drive's cycle, for the bus-load proof.
struct QddFrameSpec {
  const char* name = "";
  std::uint32_t id = 0;
  std::uint8_t len = 0;
  bool fd = false;
  bool extended = false;
  double per_cycle = 1.0;
};
/// Every frame the drive's cycle puts on the bus at its worst, commands
/// and replies (and the ODrive heartbeat at its share); `cycle_s` the
/// control period. Returns how many of `out` it filled (<= 4).
std::size_t qdd_cycle_frames(const QddConfig& c, double cycle_s, std::span<QddFrameSpec> out) noexcept;

class QddDrive {
 public:
  explicit QddDrive(const QddConfig& c) noexcept : config_(c) {}

  /// Feeds one received frame; false if it is not this drive's. RT-safe.
  bool on_frame(const CanFrame& f, std::int64_t now_ns) noexcept;
  void begin_cycle() noexcept { fresh_ = 0; }
  /// This cycle's feedback has arrived (MIT, moteus: the reply; ODrive:
  /// encoder estimates and torques). RT-safe.
  [[nodiscard]] bool feedback_complete() const noexcept;
  [[nodiscard]] bool any_feedback() const noexcept { return fresh_ != 0; }
  /// ODrive: no heartbeat for longer than its timeout since start_watch(). RT-safe.
  [[nodiscard]] bool heartbeat_expired(std::int64_t now_ns) const noexcept;
  void start_watch(std::int64_t now_ns) noexcept { watch_since_ns_ = now_ns; }
  [[nodiscard]] std::int64_t last_feedback_ns() const noexcept { return last_feedback_ns_; }

  /// What the controller wants: torque on, or off. RT-safe.
  void set_enabled(bool on) noexcept {
    if (on != want_enabled_) odrive_request_age_ = 1U << 30;  // a new request goes at once
    if (!on) reached_enabled_ = false;                        // a later enable is a new one (as Cia402Node)
    want_enabled_ = on;
  }
  /// This cycle's frame for a joint torque (ignored while disabled) into
  /// `out` (kQddMaxFramesPerCycle); returns how many. RT-safe.
  std::size_t command(double tau_joint_Nm, std::span<CanFrame> out) noexcept;
  /// Before the first cycle (ODrive: torque control, passthrough input). Returns how many.
  std::size_t startup_frames(std::span<CanFrame> out) const noexcept;
  /// The frame that takes the torque off at once (MIT exit motor mode,
  /// moteus stop, ODrive idle): the last word of a safe stop. RT-safe.
  [[nodiscard]] CanFrame stop_frame() const noexcept;

  [[nodiscard]] JointFeedback feedback() const noexcept { return feedback_; }
  [[nodiscard]] QddState state() const noexcept { return state_; }
  /// The drive may apply torque (anything but confirmed disabled). RT-safe.
  [[nodiscard]] bool applies_torque() const noexcept { return state_ != QddState::kDisabled; }
  /// The drive reported a fault (latched): MIT error byte, moteus mode 1 or
  /// 11 (its watchdog), ODrive axis error. fault_code() says which. RT-safe.
  [[nodiscard]] bool fault_seen() const noexcept { return fault_seen_; }
  [[nodiscard]] std::uint32_t fault_code() const noexcept { return fault_code_; }
  /// The drive left enabled on its own while the controller wanted it on,
  /// into a state that is not a fault (latched). MIT cannot tell. RT-safe.
  [[nodiscard]] bool dropped_out() const noexcept { return dropped_out_; }
  [[nodiscard]] const QddConfig& config() const noexcept { return config_; }

 private:
  void on_state(QddState s) noexcept;
  void fresh(std::uint8_t bit, std::int64_t now_ns) noexcept;
  bool on_mit(const CanFrame& f, std::int64_t now_ns) noexcept;
  bool on_moteus(const CanFrame& f, std::int64_t now_ns) noexcept;
  bool on_odrive(const CanFrame& f, std::int64_t now_ns) noexcept;

  QddConfig config_;
  JointFeedback feedback_;
  QddState state_ = QddState::kUnknown;
  bool want_enabled_ = false;
  bool reached_enabled_ = false;
  bool dropped_out_ = false;
  bool fault_seen_ = false;
  std::uint32_t fault_code_ = 0;
  std::uint8_t fresh_ = 0;
  std::int64_t last_feedback_ns_ = 0;
  /// MIT: what the frames sent and not yet answered asked, oldest first
  /// (the drive answers each frame it takes, in order): kEnterMotorMode (a
  /// command counts as that) or kExitMotorMode. Two at most: a frame
  /// older than that lost its reply.
  std::array<MitSpecial, 2> mit_pending_{};
  std::uint8_t mit_pending_count_ = 0;
  void mit_sent(MitSpecial asked) noexcept;
  std::int64_t last_heartbeat_ns_ = 0;
  bool heartbeat_seen_ = false;
  std::int64_t watch_since_ns_ = 0;
  std::uint32_t odrive_request_age_ = 1U << 30;  ///< cycles since the last Set_Axis_State (none yet: due)
};

}  // namespace tandem::drivers
