#include "drivers/motor/sdo_client.hpp"
#include "error/error.hpp"

#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string>

#include "drivers/motor/canopen.hpp"
#include "rt/periodic_clock.hpp"

namespace tandem::drivers {
namespace {

std::string where(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "SDO node %u object 0x%04X:%02X", node, index, sub);
  return buf;
}

// Polls `bus` until `take` accepts a frame (true) or timing.timeout_ns has
// passed (false). Simulated buses in lock-step have no wall-clock relation:
// the number of polls bounds the wait there as well.
template <class Take>
bool poll_frames(CanBus& bus, const SdoTiming& timing, Take&& take) {
  const std::int64_t deadline = rt::monotonic_ns() + timing.timeout_ns;
  for (long polls = 0; rt::monotonic_ns() < deadline && polls < 1'000'000; ++polls) {
    CanFrame buf[16];
    std::size_t n = 0;
    (void)bus.receive(buf, n);
    for (std::size_t i = 0; i < n; ++i) {
      if (take(buf[i])) return true;
    }
    if (timing.idle) timing.idle();
  }
  return false;
}

SdoResponse transfer(CanBus& bus, std::uint8_t node, const SdoRequest& rq, const SdoTiming& timing) {
  const CanFrame f = encode_sdo_request(node, rq);
  std::size_t sent = 0;
  const CanStatus s = bus.send({&f, 1}, sent);
  if (s != CanStatus::kOk || sent != 1) {
    throw IoError(where(node, rq.index, rq.subindex) + ": request not sent: " + to_string(s));
  }
  SdoResponse got;
  const bool answered = poll_frames(bus, timing, [&](const CanFrame& in) {
    SdoResponse r;
    if (!decode_sdo_response(in, node, r) || r.index != rq.index || r.subindex != rq.subindex) return false;
    if (r.abort) {
      char code[16];
      std::snprintf(code, sizeof code, "0x%08X", r.value);
      throw IoError(where(node, rq.index, rq.subindex) + ": aborted by the node, code " + code);
    }
    got = r;
    return true;
  });
  if (answered) return got;
  throw IoError(where(node, rq.index, rq.subindex) + ": no response within " +
                std::to_string(timing.timeout_ns / 1'000'000) + " ms");
}

}  // namespace

std::uint32_t sdo_read(CanBus& bus, std::uint8_t node_id, std::uint16_t index, std::uint8_t subindex,
                       const SdoTiming& timing) {
  const SdoResponse r = transfer(bus, node_id, SdoRequest{false, index, subindex, 0, 0}, timing);
  if (r.write_ack) throw IoError(where(node_id, index, subindex) + ": write ack to a read");
  return r.value;
}

void sdo_write(CanBus& bus, std::uint8_t node_id, std::uint16_t index, std::uint8_t subindex,
               std::uint32_t value, std::uint8_t size, const SdoTiming& timing) {
  const SdoResponse r = transfer(bus, node_id, SdoRequest{true, index, subindex, value, size}, timing);
  if (!r.write_ack) throw IoError(where(node_id, index, subindex) + ": read data in reply to a write");
}

std::optional<NmtState> heartbeat_state(CanBus& bus, std::uint8_t node_id, const SdoTiming& timing) {
  std::optional<NmtState> state;
  (void)poll_frames(bus, timing, [&](const CanFrame& f) {
    std::uint8_t id = 0;
    NmtState st{};
    if (!decode_heartbeat(f, id, st) || id != node_id) return false;
    state = st;
    return true;
  });
  return state;
}

std::string nmt_state_name(NmtState s) {
  switch (s) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", static_cast<unsigned>(s));
  return buf;
}

}  // namespace tandem::drivers
