#include "rt/phase_stats.hpp"

namespace tandem::rt {

std::string_view phase_name(Phase p) noexcept {
  switch (p) {
    case Phase::kWakeup:
      return "wakeup";
    case Phase::kReceive:
      return "receive";
    case Phase::kDynamics:
      return "dynamics";
    case Phase::kControl:
      return "control";
    case Phase::kSend:
      return "send";
    case Phase::kIpc:
      return "ipc";
    case Phase::kCycle:
      return "cycle";
    case Phase::kCount:
      break;
  }
  return "?";
}

}  // namespace tandem::rt
