#pragma once
// Between LCM bytes (lcmt_gains, lcmt_gains_ack) and the plain request /
// verdict types of gains/gate.hpp. Decoding never trusts the bytes: every
// failure is classified (garbage, truncated, oversize) for the ack.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gains/auth.hpp"
#include "gains/gate.hpp"
#include "gains/request.hpp"
#include "tandem/lcmt_gains.hpp"
#include "tandem/lcmt_gains_ack.hpp"

namespace tandem::gains {

struct DecodedRequest {
  GainsReason reason = GainsReason::kOk;  ///< kOk, kGarbage, kTruncated or kOversize
  std::string detail;
  GainsRequest request;  ///< valid only if reason == kOk
};

/// Decodes one received LCM payload.
[[nodiscard]] DecodedRequest decode_gains_request(const void* data, std::size_t size,
                                                  const GainsLimits& limits);

/// The LCM message for `req` (tandem-gains side).
[[nodiscard]] tandem::lcmt_gains to_lcm(const GainsRequest& req);

/// Encoded bytes of any generated LCM message.
template <class Msg>
[[nodiscard]] std::vector<std::uint8_t> encode_lcm(const Msg& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  (void)m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

/// Fills everything of an ack but the cycles: verdict, reason, field, detail,
/// the gain set (names + values) and the unsigned-mode warning.
[[nodiscard]] tandem::lcmt_gains_ack make_ack(const GainsGate& gate, std::int64_t seq, const GainsVerdict& v,
                                              const GainValues& running);

/// Signs an ack with the vehicle's key: mac = crypto_auth over the ack
/// encoded with an empty mac (LCM encoding is deterministic), under its own
/// domain, so a request's MAC can never pass for an ack's.
void sign_ack(tandem::lcmt_gains_ack& ack, const GainsKey& key);
/// True if the ack carries a MAC that matches `key` (constant time).
[[nodiscard]] bool verify_ack(const tandem::lcmt_gains_ack& ack, const GainsKey& key) noexcept;

}  // namespace tandem::gains
