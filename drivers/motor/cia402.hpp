#pragma once
// CiA 402 power state machine: statusword decoding and controlword commands
// (controller side, Cia402Master), and the drive's own state machine
// (Cia402Device) that the simulated plant runs and the tests drive.
#include <cstdint>

namespace tandem::drivers {

enum class Cia402State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

[[nodiscard]] const char* to_string(Cia402State s) noexcept;

/// Statusword (0x6041) -> state, by the masks of CiA 402-2 table 30. RT-safe.
[[nodiscard]] Cia402State decode_statusword(std::uint16_t statusword) noexcept;

/// The power stage may still produce torque in `s`: operation-enabled, and
/// the two states that ramp down with it on (quick-stop-active,
/// fault-reaction-active). Everything else is disabled. RT-safe.
[[nodiscard]] constexpr bool applies_torque(Cia402State s) noexcept {
  return s == Cia402State::kOperationEnabled || s == Cia402State::kQuickStopActive ||
         s == Cia402State::kFaultReactionActive;
}

namespace controlword {
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;  ///< also "disable operation"
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kFaultReset = 0x0080;  ///< acts on the rising edge of bit 7
}  // namespace controlword

inline constexpr std::int8_t kModeCyclicSyncTorque = 10;  ///< 0x6060 value for CST

/// Controller side: one controlword per cycle that walks the drive towards
/// operation-enabled (when enabled) or ready-to-switch-on (when not). A
/// fault is left alone until request_fault_reset(): a faulted drive never
/// comes back on its own (DESIGN.md, Safety).
class Cia402Master {
 public:
  void set_enabled(bool enabled) noexcept { enabled_ = enabled; }
  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  /// Asks for one fault reset (rising edge of bit 7) next time the drive is in fault.
  void request_fault_reset() noexcept { reset_requested_ = true; }
  /// Next controlword for the drive's last statusword. RT-safe.
  [[nodiscard]] std::uint16_t update(std::uint16_t statusword) noexcept;
  [[nodiscard]] Cia402State last_state() const noexcept { return state_; }

 private:
  bool enabled_ = false;
  bool reset_requested_ = false;
  std::uint16_t last_cw_ = 0;
  Cia402State state_ = Cia402State::kNotReadyToSwitchOn;
};

/// Drive side: applies controlwords like a CiA 402 drive (transitions 2..16).
class Cia402Device {
 public:
  /// Power-up: transitions 0 and 1 happen at once (not ready -> switch-on disabled).
  Cia402Device() noexcept : state_(Cia402State::kSwitchOnDisabled) {}
  void apply_controlword(std::uint16_t cw) noexcept;
  /// A drive fault (transition 13); the reaction completes at the next
  /// apply_controlword or complete_fault_reaction() (transition 14).
  void raise_fault(std::uint16_t error_code) noexcept;
  void complete_fault_reaction() noexcept;
  /// The drive's own quick stop (a local input, its firmware): transition
  /// 11 without a controlword, operation-enabled -> quick-stop-active.
  void quick_stop() noexcept;
  /// Safe torque off (the STO input): the power stage is off, the drive
  /// reports switch-on-disabled without a fault (as many drives do).
  void safe_torque_off() noexcept;
  [[nodiscard]] std::uint16_t statusword() const noexcept;
  [[nodiscard]] Cia402State state() const noexcept { return state_; }
  [[nodiscard]] std::uint16_t error_code() const noexcept { return error_code_; }
  /// True only in operation-enabled: the drive applies the target torque.
  [[nodiscard]] bool torque_enabled() const noexcept { return state_ == Cia402State::kOperationEnabled; }

 private:
  Cia402State state_;
  std::uint16_t last_cw_ = 0;
  std::uint16_t error_code_ = 0;
};

}  // namespace tandem::drivers
