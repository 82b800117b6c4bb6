#include "drivers/motor/cia402.hpp"

namespace tandem::drivers {

const char* to_string(Cia402State s) noexcept {
  switch (s) {
    case Cia402State::kNotReadyToSwitchOn:
      return "not-ready-to-switch-on";
    case Cia402State::kSwitchOnDisabled:
      return "switch-on-disabled";
    case Cia402State::kReadyToSwitchOn:
      return "ready-to-switch-on";
    case Cia402State::kSwitchedOn:
      return "switched-on";
    case Cia402State::kOperationEnabled:
      return "operation-enabled";
    case Cia402State::kQuickStopActive:
      return "quick-stop-active";
    case Cia402State::kFaultReactionActive:
      return "fault-reaction-active";
    case Cia402State::kFault:
      return "fault";
  }
  return "?";
}

Cia402State decode_statusword(std::uint16_t sw) noexcept {
  if ((sw & 0x4FU) == 0x00U) return Cia402State::kNotReadyToSwitchOn;
  if ((sw & 0x4FU) == 0x40U) return Cia402State::kSwitchOnDisabled;
  if ((sw & 0x6FU) == 0x21U) return Cia402State::kReadyToSwitchOn;
  if ((sw & 0x6FU) == 0x23U) return Cia402State::kSwitchedOn;
  if ((sw & 0x6FU) == 0x27U) return Cia402State::kOperationEnabled;
  if ((sw & 0x6FU) == 0x07U) return Cia402State::kQuickStopActive;
  if ((sw & 0x4FU) == 0x0FU) return Cia402State::kFaultReactionActive;
  if ((sw & 0x4FU) == 0x08U) return Cia402State::kFault;
  return Cia402State::kNotReadyToSwitchOn;  // reserved patterns: treat as not ready
}

std::uint16_t Cia402Master::update(std::uint16_t statusword) noexcept {
  namespace cw = controlword;
  state_ = decode_statusword(statusword);
  std::uint16_t out = cw::kShutdown;
  switch (state_) {
    case Cia402State::kFault:
      if (reset_requested_ && (last_cw_ & cw::kFaultReset) == 0) {
        out = cw::kFaultReset;  // rising edge
        reset_requested_ = false;
      } else {
        out = cw::kDisableVoltage;
      }
      break;
    case Cia402State::kFaultReactionActive:
    case Cia402State::kQuickStopActive:
      out = cw::kDisableVoltage;
      break;
    case Cia402State::kNotReadyToSwitchOn:
    case Cia402State::kSwitchOnDisabled:
      out = cw::kShutdown;
      break;
    case Cia402State::kReadyToSwitchOn:
      out = enabled_ ? cw::kSwitchOn : cw::kShutdown;
      break;
    case Cia402State::kSwitchedOn:
      out = enabled_ ? cw::kEnableOperation : cw::kShutdown;
      break;
    case Cia402State::kOperationEnabled:
      out = enabled_ ? cw::kEnableOperation : cw::kSwitchOn;
      break;
  }
  last_cw_ = out;
  return out;
}

void Cia402Device::quick_stop() noexcept {
  if (state_ == Cia402State::kOperationEnabled) state_ = Cia402State::kQuickStopActive;
}

void Cia402Device::safe_torque_off() noexcept {
  if (state_ != Cia402State::kFault && state_ != Cia402State::kFaultReactionActive)
    state_ = Cia402State::kSwitchOnDisabled;
}

void Cia402Device::apply_controlword(std::uint16_t cw) noexcept {
  const bool reset_edge = (cw & 0x80U) != 0 && (last_cw_ & 0x80U) == 0;
  last_cw_ = cw;
  if (state_ == Cia402State::kFaultReactionActive) complete_fault_reaction();
  if (state_ == Cia402State::kFault) {
    if (reset_edge) {  // 15
      state_ = Cia402State::kSwitchOnDisabled;
      error_code_ = 0;
    }
    return;
  }
  if ((cw & 0x80U) != 0) return;  // fault reset bit outside fault: command ignored
  const bool disable_voltage = (cw & 0x02U) == 0;
  const bool quick_stop = !disable_voltage && (cw & 0x04U) == 0;
  const bool shutdown = (cw & 0x07U) == 0x06U;
  const bool switch_on = (cw & 0x0FU) == 0x07U;
  const bool enable = (cw & 0x0FU) == 0x0FU;
  switch (state_) {
    case Cia402State::kNotReadyToSwitchOn:
      state_ = Cia402State::kSwitchOnDisabled;
      break;
    case Cia402State::kSwitchOnDisabled:
      if (shutdown) state_ = Cia402State::kReadyToSwitchOn;  // 2
      break;
    case Cia402State::kReadyToSwitchOn:
      if (disable_voltage || quick_stop)
        state_ = Cia402State::kSwitchOnDisabled;  // 7
      else if (switch_on)
        state_ = Cia402State::kSwitchedOn;  // 3
      else if (enable)
        state_ = Cia402State::kOperationEnabled;  // 3 + 4 (allowed)
      break;
    case Cia402State::kSwitchedOn:
      if (disable_voltage || quick_stop)
        state_ = Cia402State::kSwitchOnDisabled;  // 10
      else if (shutdown)
        state_ = Cia402State::kReadyToSwitchOn;  // 6
      else if (enable)
        state_ = Cia402State::kOperationEnabled;  // 4
      break;
    case Cia402State::kOperationEnabled:
      if (disable_voltage)
        state_ = Cia402State::kSwitchOnDisabled;  // 9
      else if (quick_stop)
        state_ = Cia402State::kQuickStopActive;  // 11
      else if (shutdown)
        state_ = Cia402State::kReadyToSwitchOn;  // 8
      else if (switch_on)
        state_ = Cia402State::kSwitchedOn;  // 5
      break;
    case Cia402State::kQuickStopActive:
      // The quick-stop ramp of a torque drive is immediate: 12 on disable voltage, 16 on enable.
      if (disable_voltage)
        state_ = Cia402State::kSwitchOnDisabled;
      else if (enable)
        state_ = Cia402State::kOperationEnabled;
      break;
    case Cia402State::kFaultReactionActive:
    case Cia402State::kFault:
      break;
  }
}

void Cia402Device::raise_fault(std::uint16_t error_code) noexcept {
  error_code_ = error_code;
  state_ = Cia402State::kFaultReactionActive;  // 13
}

void Cia402Device::complete_fault_reaction() noexcept {
  if (state_ == Cia402State::kFaultReactionActive) state_ = Cia402State::kFault;  // 14
}

std::uint16_t Cia402Device::statusword() const noexcept {
  constexpr std::uint16_t kVoltage = 0x0010;  // bit 4; bit 5 set = quick stop not active
  switch (state_) {
    case Cia402State::kNotReadyToSwitchOn:
      return 0x0000;
    case Cia402State::kSwitchOnDisabled:
      return 0x0040;
    case Cia402State::kReadyToSwitchOn:
      return 0x0021 | kVoltage;
    case Cia402State::kSwitchedOn:
      return 0x0023 | kVoltage;
    case Cia402State::kOperationEnabled:
      return 0x0027 | kVoltage;
    case Cia402State::kQuickStopActive:
      return 0x0007 | kVoltage;
    case Cia402State::kFaultReactionActive:
      return 0x000F | kVoltage;
    case Cia402State::kFault:
      return 0x0008;
  }
  return 0;
}

}  // namespace tandem::drivers
