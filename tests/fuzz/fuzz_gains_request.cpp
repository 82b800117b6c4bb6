// A received TANDEM_<VEHICLE>_GAINS payload through what tandem-side does with
// it (side/side_core.cpp on_gains): decode_gains_request, then the gate
// (gains/gate.hpp) at rest and while moving, in three configurations: signed
// only (the request as received, and the same request re-signed with the
// gate's key, so that the value checks run behind a passing MAC), and the
// lab bench's unsigned mode; then the ack as it is published.
// Checked: decoding never throws and classifies every refusal as garbage,
// truncated or oversize; a refused request leaves the running gains as they
// were; an accepted set changes only the gains it names, only to finite
// values inside the table's ranges, and while moving only those that may
// change then; a query changes nothing; every ack encodes to exactly the
// bytes it declares and decodes back.
// Input: the LCM payload itself (corpus: lcmt_gains messages from make_seeds).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gains/auth.hpp"
#include "gains/gate.hpp"
#include "gains/lcm_codec.hpp"
#include "tests/fuzz/fuzz_input.hpp"
#include "tests/fuzz/lcm_fixture.hpp"

namespace {

using namespace tandem::gains;

bool named(const GainsRequest& r, std::size_t index) {
  for (const std::string& n : r.names) {
    if (find_gain(n) == index) return true;
  }
  return false;
}

void check_verdict(const GainsRequest& r, const GainsVerdict& v, const GainValues& current, bool moving) {
  FUZZ_CHECK(v.reason != GainsReason::kGarbage && v.reason != GainsReason::kNotApplied &&
             v.reason != GainsReason::kNoRt);
  if (!v.ok() || r.op == static_cast<std::int8_t>(GainsOp::kGet)) {
    FUZZ_CHECK(v.next == current);
    return;
  }
  FUZZ_CHECK(first_out_of_range(v.next) == kNumGains);
  for (std::size_t i = 0; i < kNumGains; ++i) {
    if (v.next[i] == current[i]) continue;
    FUZZ_CHECK(std::isfinite(v.next[i]) && named(r, i));
    FUZZ_CHECK(!moving || kGainFields[i].may_change_while_moving);
  }
}

void check_ack(const GainsGate& gate, std::int64_t seq, const GainsVerdict& v, const GainValues& running) {
  const tandem::lcmt_gains_ack ack = make_ack(gate, seq, v, running);
  // LCM::publish sends getEncodedSize() bytes of a new[] buffer that encode()
  // fills: every one of them must be written (LCM writes a string up to its
  // first NUL but counts its size(), so a NUL inside leaves heap bytes unset).
  const int size = ack.getEncodedSize();
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  FUZZ_CHECK(ack.encode(bytes.data(), 0, size) == size);
  tandem::lcmt_gains_ack back;
  FUZZ_CHECK(back.decode(bytes.data(), 0, size) == size);
  FUZZ_CHECK(back.reason_code == static_cast<std::int16_t>(v.reason) && back.accepted == v.ok());
}

GainsGate make_gate(bool allow_unsigned) {
  GainsGateConfig c;
  c.vehicle = tandem::fuzz::kLcmVehicle;
  if (!allow_unsigned) c.key = tandem::fuzz::lcm_test_key();
  c.allow_unsigned = allow_unsigned;
  return GainsGate(std::move(c), SequenceStore{});  // memory only: every input starts at seq 0
}

// One gate decision with its checks, as tandem-side makes it.
void decide(bool allow_unsigned, const GainsRequest& r, bool moving) {
  GainsGate gate = make_gate(allow_unsigned);
  const GainValues current = default_gains();
  const GainsVerdict v = gate.check(r, tandem::fuzz::kLcmNowUs, current, moving);
  check_verdict(r, v, current, moving);
  check_ack(gate, r.seq, v, v.ok() ? v.next : current);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const GainsLimits limits;
  const DecodedRequest d = decode_gains_request(data, size, limits);
  if (d.reason != GainsReason::kOk) {
    FUZZ_CHECK(d.reason == GainsReason::kGarbage || d.reason == GainsReason::kTruncated ||
               d.reason == GainsReason::kOversize);
    FUZZ_CHECK(size <= limits.max_message_bytes || d.reason == GainsReason::kOversize);
    // What tandem-side acks for bytes it could not decode.
    check_ack(make_gate(true), 0, GainsVerdict{d.reason, "", d.detail, default_gains()}, default_gains());
    return 0;
  }
  FUZZ_CHECK(d.request.names.size() == d.request.values.size());
  GainsRequest resigned = d.request;
  sign_request(resigned, tandem::fuzz::lcm_test_key());
  for (const bool moving : {false, true}) {
    decide(false, d.request, moving);
    decide(false, resigned, moving);
    decide(true, d.request, moving);
  }
  return 0;
}
