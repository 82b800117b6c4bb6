#include "drivers/motor/sim_drive.hpp"

namespace tandem::drivers {

SimulatedCia402Node::SimulatedCia402Node(const Cia402NodeConfig& config) noexcept : config_(config) {
  (void)add_object({0x1000, 0, 4, false, 0x00020192});  // device type: CiA 402 drive
  (void)add_object({0x1017, 0, 2, true, 100});          // producer heartbeat time, ms
  (void)add_object({0x6060, 0, 1, true, 0});            // modes of operation
  (void)add_object({0x6061, 0, 1, false, 0});           // modes of operation display
  (void)add_object({0x6076, 0, 4, true, 1000});         // motor rated torque, mN m
  (void)add_object({0x1006, 0, 4, true, 0});            // communication cycle period, us
  // Abort connection option, as shipped: 0 = no reaction. tandem-rt writes
  // 1 (fault) at start-up; until then a dead controller would leave the
  // torque on (the tests rely on this default to show that write).
  (void)add_object({0x6007, 0, 2, true, 0});
}

bool SimulatedCia402Node::abort_connection(CanFrame& emcy) noexcept {
  const OdEntry* option = object(0x6007, 0);
  const std::uint32_t reaction = option != nullptr ? option->value : 0;
  if (reaction == 0 || !device_.torque_enabled()) return false;
  if (reaction == 1) {
    emcy = raise_fault(kEmcySyncLost);
  } else {  // 2 disable voltage, 3 quick stop: both end in switch-on-disabled here
    device_.safe_torque_off();
    Emcy e;
    e.error_code = kEmcySyncLost;
    e.error_register = 0x10;  // communication error
    emcy = encode_emcy(config_.node_id, e);
  }
  return true;
}

bool SimulatedCia402Node::sync_watchdog(std::int64_t now_ns, CanFrame& emcy) noexcept {
  if (sync_pending_) {
    sync_pending_ = false;
    last_sync_ns_ = now_ns;
  }
  if (config_.sync_timeout_ns <= 0 || !device_.torque_enabled()) {
    last_sync_ns_ = -1;  // re-armed by the next SYNC once enabled
    return false;
  }
  if (last_sync_ns_ < 0) {
    last_sync_ns_ = now_ns;
    return false;
  }
  if (now_ns - last_sync_ns_ <= config_.sync_timeout_ns) return false;
  last_sync_ns_ = -1;
  return abort_connection(emcy);
}

bool SimulatedCia402Node::add_object(const OdEntry& e) noexcept {
  if (od_count_ >= kMaxOdEntries) return false;
  od_[od_count_++] = e;
  return true;
}

const SimulatedCia402Node::OdEntry* SimulatedCia402Node::object(std::uint16_t index,
                                                                std::uint8_t subindex) const noexcept {
  for (std::size_t i = 0; i < od_count_; ++i) {
    if (od_[i].index == index && od_[i].subindex == subindex) return &od_[i];
  }
  return nullptr;
}

CanFrame SimulatedCia402Node::raise_fault(std::uint16_t error_code) noexcept {
  device_.raise_fault(error_code);
  Emcy e;
  e.error_code = error_code;
  e.error_register = 0x01;  // generic error
  return encode_emcy(config_.node_id, e);
}

std::size_t SimulatedCia402Node::on_frame(const CanFrame& f, std::span<CanFrame> out) noexcept {
  std::size_t n = 0;
  NmtCommand cmd{};
  std::uint8_t target = 0;
  if (decode_nmt(f, cmd, target)) {
    if (target != 0 && target != config_.node_id) return 0;
    switch (cmd) {
      case NmtCommand::kStart:
        nmt_ = NmtState::kOperational;
        break;
      case NmtCommand::kStop:
      case NmtCommand::kEnterPreOperational: {
        // Leaving operational ends the PDOs the torque came by: a
        // communication error, answered by the abort-connection option
        // 0x6007. The controller's last resort when its safe stop is not
        // confirmed. (No EMCY: a stopped node sends none.)
        CanFrame unused;
        if (nmt_ == NmtState::kOperational) (void)abort_connection(unused);
        nmt_ = cmd == NmtCommand::kStop ? NmtState::kStopped : NmtState::kPreOperational;
        break;
      }
      case NmtCommand::kResetNode:
      case NmtCommand::kResetCommunication:
        device_ = Cia402Device{};
        nmt_ = NmtState::kPreOperational;
        if (!out.empty()) out[n++] = encode_heartbeat(config_.node_id, NmtState::kBootUp);
        break;
    }
    return n;
  }
  if (!f.error && f.id == kSyncCobId && f.len == 0) {
    sync_pending_ = true;
    if (nmt_ != NmtState::kOperational) return 0;
    device_.complete_fault_reaction();
    feedback_[PdoObject::kStatusword] = device_.statusword();
    for (std::uint8_t i = 0; i < config_.tpdo_count && n < out.size(); ++i) {
      out[n++] = encode_pdo(config_.tpdo[i], feedback_);
    }
    return n;
  }
  if (decode_pdo(config_.rpdo, f, targets_)) {
    const auto cw = static_cast<std::uint16_t>(targets_[PdoObject::kControlword]);
    const bool ignored = ignore_disable_ && device_.torque_enabled() && (cw & 0x0FU) != 0x0FU;
    if (nmt_ == NmtState::kOperational && !ignored) device_.apply_controlword(cw);
    return 0;
  }
  SdoRequest req;
  if (decode_sdo_request(f, config_.node_id, req) && nmt_ != NmtState::kStopped) {
    SdoResponse rsp;
    rsp.index = req.index;
    rsp.subindex = req.subindex;
    OdEntry* e = nullptr;
    for (std::size_t i = 0; i < od_count_; ++i) {
      if (od_[i].index == req.index && od_[i].subindex == req.subindex) e = &od_[i];
    }
    if (e == nullptr) {
      rsp.abort = true;
      rsp.value = kSdoAbortNoObject;
    } else if (req.write && !e->writable) {
      rsp.abort = true;
      rsp.value = kSdoAbortReadOnly;
    } else if (req.write) {
      e->value = req.value;
      rsp.write_ack = true;
      if (req.index == 0x6060) {  // mode display follows the mode
        for (std::size_t i = 0; i < od_count_; ++i) {
          if (od_[i].index == 0x6061) od_[i].value = req.value;
        }
      }
    } else {
      rsp.value = e->value;
      rsp.size = e->size;
    }
    if (!out.empty()) out[n++] = encode_sdo_response(config_.node_id, rsp);
  }
  return n;
}

}  // namespace tandem::drivers
