// CiA 301 frames of one node (drivers/motor/canopen.hpp): decode_nmt,
// decode_heartbeat, decode_emcy, decode_sdo_request, decode_sdo_response on
// every frame. Properties: a decoder reads nothing past the payload length
// (same result for any bytes beyond it), and what it accepts encodes back
// to the same fields (NMT and EMCY: to the same bytes).
// Input: [node id u8] then frame records (tests/fuzz/can_input.hpp).
#include <array>
#include <cstddef>
#include <cstdint>

#include "drivers/motor/canopen.hpp"
#include "tests/fuzz/can_input.hpp"

namespace {

using namespace tandem::drivers;
using tandem::fuzz::FuzzInput;

bool same(const Emcy& a, const Emcy& b) {
  return a.error_code == b.error_code && a.error_register == b.error_register && a.vendor == b.vendor;
}
bool same(const SdoRequest& a, const SdoRequest& b) {
  // value and size mean something for a download (write) only.
  return a.write == b.write && a.index == b.index && a.subindex == b.subindex &&
         (!a.write || (a.value == b.value && a.size == b.size));
}
bool same(const SdoResponse& a, const SdoResponse& b) {
  return a.abort == b.abort && a.write_ack == b.write_ack && a.index == b.index && a.subindex == b.subindex &&
         a.value == b.value && a.size == b.size;
}
bool same_payload(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.len != b.len) return false;
  for (std::size_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

void check_nmt(const CanFrame& f, const CanFrame& g) {
  NmtCommand cmd{}, cmd2{};
  std::uint8_t node = 0, node2 = 0;
  const bool ok = decode_nmt(f, cmd, node);
  FUZZ_CHECK(ok == decode_nmt(g, cmd2, node2));
  if (!ok) return;
  FUZZ_CHECK(cmd == cmd2 && node == node2);
  FUZZ_CHECK(same_payload(encode_nmt(cmd, node), f));
}

void check_heartbeat(const CanFrame& f, const CanFrame& g) {
  std::uint8_t node = 0, node2 = 0;
  NmtState st{}, st2{};
  const bool ok = decode_heartbeat(f, node, st);
  FUZZ_CHECK(ok == decode_heartbeat(g, node2, st2));
  if (!ok) return;
  FUZZ_CHECK(node == node2 && st == st2);
  FUZZ_CHECK(node >= 1 && node <= 127);
  std::uint8_t node3 = 0;
  NmtState st3{};
  FUZZ_CHECK(decode_heartbeat(encode_heartbeat(node, st), node3, st3) && node3 == node && st3 == st);
}

void check_emcy(const CanFrame& f, const CanFrame& g, std::uint8_t node) {
  Emcy e, e2;
  const bool ok = decode_emcy(f, node, e);
  FUZZ_CHECK(ok == decode_emcy(g, node, e2));
  if (!ok) return;
  FUZZ_CHECK(same(e, e2));
  FUZZ_CHECK(same_payload(encode_emcy(node, e), f));
}

void check_sdo(const CanFrame& f, const CanFrame& g, std::uint8_t node) {
  SdoRequest q, q2, q3;
  const bool q_ok = decode_sdo_request(f, node, q);
  FUZZ_CHECK(q_ok == decode_sdo_request(g, node, q2));
  if (q_ok) {
    FUZZ_CHECK(same(q, q2));
    FUZZ_CHECK(decode_sdo_request(encode_sdo_request(node, q), node, q3) && same(q, q3));
  }
  SdoResponse r, r2, r3;
  const bool r_ok = decode_sdo_response(f, node, r);
  FUZZ_CHECK(r_ok == decode_sdo_response(g, node, r2));
  if (r_ok) {
    FUZZ_CHECK(same(r, r2));
    FUZZ_CHECK(decode_sdo_response(encode_sdo_response(node, r), node, r3) && same(r, r3));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  // Any byte: node 0 and 128..255 are not valid CANopen ids, and the
  // decoders must still be safe with them (a vehicle file is checked, a bus is not).
  const std::uint8_t node = in.u8();
  const std::array<std::uint32_t, 5> ids{kNmtCobId, kEmcyBase + node, kSdoTxBase + node, kSdoRxBase + node,
                                         kHeartbeatBase + node};
  while (!in.empty()) {
    const CanFrame f = tandem::fuzz::read_frame(in, ids, 0x00);
    const CanFrame g = tandem::fuzz::repoisoned(f, 0xFF);
    check_nmt(f, g);
    check_heartbeat(f, g);
    check_emcy(f, g, node);
    check_sdo(f, g, node);
  }
  return 0;
}
