#include "drivers/can/can_bus.hpp"

namespace tandem::drivers {

const char* to_string(BusState s) noexcept {
  switch (s) {
    case BusState::kErrorActive:
      return "error-active";
    case BusState::kErrorPassive:
      return "error-passive";
    case BusState::kBusOff:
      return "bus-off";
  }
  return "?";
}

const char* to_string(CanStatus s) noexcept {
  switch (s) {
    case CanStatus::kOk:
      return "ok";
    case CanStatus::kTxQueueFull:
      return "tx queue full";
    case CanStatus::kBusOff:
      return "bus-off";
    case CanStatus::kNotActive:
      return "not active";
    case CanStatus::kIoError:
      return "i/o error";
  }
  return "?";
}

}  // namespace tandem::drivers
