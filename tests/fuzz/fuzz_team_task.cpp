// A received TANDEM_<VEHICLE>_TEAM payload (lcmt_team_task: a whole team file
// sent by tandem-team) through the team gate of tandem-side
// (side/team_gate.hpp): decoding, vehicle, op, signature, sequence, age, then
// the team file's text through the team file parser, the grasp and the
// start. Three gates, as for gains: signed only (as received, and re-signed
// with the gate's key, so that the parser runs behind a passing MAC), and
// unsigned (lab bench); then the ack as SideCore::on_team publishes it.
// Checked: nothing but a verdict comes out (no exception); an accepted run
// carries the checked team, this vehicle's grasp in it, the text and a
// finite start; the ack encodes to exactly the bytes it declares.
// Input: the LCM payload itself (corpus: lcmt_team_task messages from make_seeds).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gains/lcm_codec.hpp"
#include "side/team_gate.hpp"
#include "tandem/lcmt_team_ack.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "tests/fuzz/lcm_fixture.hpp"

namespace {

using namespace tandem;

void check_ack(const side::TeamVerdict& v) {
  lcmt_team_ack ack{};
  ack.stamp_us = fuzz::kLcmNowUs;
  ack.vehicle = fuzz::kLcmVehicle;
  ack.seq = v.seq;
  ack.accepted = v.ok();
  ack.reason = v.reason;
  ack.detail = v.detail;
  ack.grasp = v.grasp;
  ack.cycle_received = -1;
  // LCM::publish sends getEncodedSize() bytes of a new[] buffer that encode()
  // fills: every one of them must be written (fuzz_gains_request.cpp).
  const int size = ack.getEncodedSize();
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  FUZZ_CHECK(ack.encode(bytes.data(), 0, size) == size);
}

// One gate decision with its checks; returns the verdict's reason.
std::string decide(bool allow_unsigned, const void* data, std::size_t size) {
  side::TeamGateConfig c;
  c.vehicle = fuzz::kLcmVehicle;
  c.member = fuzz::kLcmVehicle;
  if (!allow_unsigned) c.key = fuzz::lcm_test_key();
  c.allow_unsigned = allow_unsigned;
  side::TeamGate gate(c, gains::SequenceStore{});  // memory only: every input starts at seq 0
  const side::TeamVerdict v = gate.check(data, size, fuzz::kLcmNowUs);
  if (v.ok() && v.op == side::TeamOp::kRun) {
    FUZZ_CHECK(v.team.has_value() && v.grasp >= 0 && v.grasp == v.team->grasp_of(c.member));
    FUZZ_CHECK(!v.toml.empty() && std::isfinite(v.start_clock_s) && v.start_clock_s >= 0.0);
  }
  check_ack(v);
  return v.reason;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  decide(false, data, size);
  const std::string reason = decide(true, data, size);
  // Re-signed only what the gate itself decodes: lcm-gen's decoder is not
  // safe on every byte string (the gate walks the wire format first).
  if (reason == "garbage" || reason == "oversize") return 0;
  lcmt_team_task r;
  if (r.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) return 0;
  side::sign_team_request(r, fuzz::lcm_test_key());
  const std::vector<std::uint8_t> resigned = gains::encode_lcm(r);
  decide(false, resigned.data(), resigned.size());
  return 0;
}
