#include "drivers/motor/cia402_node.hpp"

namespace tandem::drivers {

bool Cia402Node::on_frame(const CanFrame& f, std::int64_t now_ns) noexcept {
  for (std::uint8_t i = 0; i < config_.tpdo_count; ++i) {
    if (decode_pdo(config_.tpdo[i], f, feedback_)) {
      fresh_mask_ |= 1U << i;
      if (now_ns > last_feedback_ns_) last_feedback_ns_ = now_ns;
      // On the statusword as it arrives, not on the controller's next write:
      // the master would answer a drop to switch-on-disabled by walking the
      // drive back up, with the law's torque, before anyone noticed.
      const Cia402State s = state();
      if (!master_.enabled()) {
        reached_enabled_ = false;
      } else if (s == Cia402State::kOperationEnabled) {
        reached_enabled_ = true;
      } else if (reached_enabled_ && s != Cia402State::kFault && s != Cia402State::kFaultReactionActive) {
        dropped_out_ = true;
      }
      return true;
    }
  }
  std::uint8_t node = 0;
  NmtState st{};
  if (decode_heartbeat(f, node, st)) {
    if (node != config_.node_id) return false;
    nmt_ = st;
    heartbeat_seen_ = true;
    if (now_ns > last_heartbeat_ns_) last_heartbeat_ns_ = now_ns;
    return true;
  }
  if (decode_emcy(f, config_.node_id, last_emcy_)) {
    ++emcy_count_;
    if (last_emcy_.error_code != 0) emcy_error_seen_ = true;
    return true;
  }
  return false;
}

bool Cia402Node::feedback_complete() const noexcept {
  const std::uint32_t all = (1U << config_.tpdo_count) - 1U;
  return (fresh_mask_ & all) == all;
}

bool Cia402Node::heartbeat_expired(std::int64_t now_ns) const noexcept {
  if (config_.heartbeat_timeout_ns <= 0) return false;
  const std::int64_t ref =
      heartbeat_seen_ && last_heartbeat_ns_ > watch_since_ns_ ? last_heartbeat_ns_ : watch_since_ns_;
  return now_ns - ref > config_.heartbeat_timeout_ns;
}

CanFrame Cia402Node::encode_command(PdoValues& targets) noexcept {
  targets[PdoObject::kControlword] = master_.update(statusword());
  return encode_pdo(config_.rpdo, targets);
}

}  // namespace tandem::drivers
