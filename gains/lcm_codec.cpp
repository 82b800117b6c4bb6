#include "gains/lcm_codec.hpp"

#include "gains/lcm_wire.hpp"

#include <exception>
#include <string>

namespace tandem::gains {

namespace {

bool starts_with_hash(const void* data, std::size_t size) {
  if (size < 8) {
    return false;
  }
  const auto* b = static_cast<const std::uint8_t*>(data);
  std::uint64_t h = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    h = (h << 8) | b[i];
  }
  return h == static_cast<std::uint64_t>(tandem::lcmt_gains::getHash());
}

}  // namespace

DecodedRequest decode_gains_request(const void* data, std::size_t size, const GainsLimits& limits) {
  DecodedRequest out;
  if (size > limits.max_message_bytes) {
    out.reason = GainsReason::kOversize;
    out.detail = std::to_string(size) + " bytes, at most " + std::to_string(limits.max_message_bytes);
    return out;
  }
  if (!starts_with_hash(data, size)) {
    out.reason = GainsReason::kGarbage;
    out.detail = "not an lcmt_gains message (" + std::to_string(size) + " bytes, type hash differs)";
    return out;
  }
  // The wire walked first (gains/lcm_wire.hpp): hash, stamp, seq, vehicle,
  // op, num_gains, names, values, mac_len, mac.
  {
    LcmWire w(data, size);
    std::int16_t n = 0, mac_len = 0;
    bool ok = w.skip(8 + 8 + 8) && w.string() && w.skip(1) && w.i16(n) && n >= 0;
    for (std::int16_t i = 0; ok && i < n; ++i) ok = w.string();
    ok = ok && w.skip(8 * static_cast<std::size_t>(n)) && w.i16(mac_len) && mac_len >= 0 &&
         w.skip(static_cast<std::size_t>(mac_len)) && w.at_end();
    if (!ok) {
      out.reason = GainsReason::kTruncated;
      out.detail =
          "bad lcmt_gains body: a length field out of range, a string with a NUL inside or unterminated, "
          "or trailing bytes";
      return out;
    }
  }
  tandem::lcmt_gains m;
  // LCM's decoder bounds-checks reads against `size`, but a zero or negative
  // string length or array count makes it call assign()/resize() with a huge
  // size_t, which throws length_error. Both are a malformed body.
  int used = -1;
  try {
    used = m.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception&) {
    used = -1;
  }
  if (used != static_cast<int>(size)) {
    out.reason = GainsReason::kTruncated;
    out.detail = used < 0 ? "lcmt_gains body shorter than its header says, or a bad length field"
                          : "trailing bytes after the lcmt_gains body";
    return out;
  }
  if (m.num_gains < 0 || m.mac_len < 0) {
    out.reason = GainsReason::kTruncated;
    out.detail = "negative array length";
    return out;
  }
  GainsRequest& r = out.request;
  r.stamp_us = m.stamp_us;
  r.seq = m.seq;
  r.vehicle = m.vehicle;
  r.op = m.op;
  r.names = std::move(m.name);
  r.values = std::move(m.value);
  r.mac.assign(m.mac.begin(), m.mac.end());
  return out;
}

tandem::lcmt_gains to_lcm(const GainsRequest& req) {
  tandem::lcmt_gains m;
  m.stamp_us = req.stamp_us;
  m.seq = req.seq;
  m.vehicle = req.vehicle;
  m.op = req.op;
  m.num_gains = static_cast<std::int16_t>(req.names.size());
  m.name = req.names;
  m.value = req.values;
  m.mac_len = static_cast<std::int16_t>(req.mac.size());
  m.mac.assign(req.mac.begin(), req.mac.end());
  return m;
}

tandem::lcmt_gains_ack make_ack(const GainsGate& gate, std::int64_t seq, const GainsVerdict& v,
                                const GainValues& running) {
  tandem::lcmt_gains_ack a;
  a.stamp_us = 0;
  a.seq = seq;
  a.vehicle = gate.config().vehicle;
  a.accepted = v.ok();
  a.reason_code = static_cast<std::int16_t>(v.reason);
  a.reason = std::string(reason_name(v.reason));
  a.field = v.field;
  a.detail = v.detail;
  a.cycle_received = -1;
  a.cycle_applied = -1;
  a.gains_version = 0;
  a.unsigned_mode = gate.config().allow_unsigned;
  a.warning = gate.warning();
  a.num_gains = static_cast<std::int16_t>(kNumGains);
  for (std::size_t i = 0; i < kNumGains; ++i) {
    a.name.emplace_back(kGainFields[i].name);
    a.value.push_back(running[i]);
  }
  a.mac_len = 0;  // LCM types have no initializers: unsigned until sign_ack
  return a;
}

namespace {
std::vector<std::uint8_t> ack_bytes(tandem::lcmt_gains_ack ack) {
  ack.mac_len = 0;
  ack.mac.clear();
  static constexpr char kDomain[] = "tandem-gains-ack-v1";
  std::vector<std::uint8_t> b(kDomain, kDomain + sizeof kDomain);
  const std::vector<std::uint8_t> body = encode_lcm(ack);
  b.insert(b.end(), body.begin(), body.end());
  return b;
}
}  // namespace

void sign_ack(tandem::lcmt_gains_ack& ack, const GainsKey& key) {
  ack.mac = compute_mac(ack_bytes(ack), key);
  ack.mac_len = static_cast<std::int16_t>(ack.mac.size());
}

bool verify_ack(const tandem::lcmt_gains_ack& ack, const GainsKey& key) noexcept {
  try {
    return !ack.mac.empty() && check_mac(ack_bytes(ack), ack.mac, key);
  } catch (...) {  // allocation failure: not authentic
    return false;
  }
}

}  // namespace tandem::gains
