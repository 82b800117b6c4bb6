#include "side/team_gate.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <utility>

#include "gains/lcm_wire.hpp"
#include "schema/config_error.hpp"

namespace tandem::side {

std::vector<std::uint8_t> canonical_bytes(const tandem::lcmt_team_task& r) {
  gains::CanonicalWriter w("tandem-team-v1");
  w.u64(static_cast<std::uint64_t>(r.stamp_us));
  w.u64(static_cast<std::uint64_t>(r.seq));
  w.str(r.vehicle);
  w.str(r.member);
  w.byte(static_cast<std::uint8_t>(r.op));
  w.str(r.team);
  w.str(r.toml);
  w.f64(r.start_clock_s);
  return w.bytes();
}

void sign_team_request(tandem::lcmt_team_task& req, const gains::GainsKey& key) {
  req.mac = gains::compute_mac(canonical_bytes(req), key);
  req.mac_len = static_cast<std::int16_t>(req.mac.size());
}

std::vector<std::uint8_t> canonical_bytes(const tandem::lcmt_team_ack& a) {
  gains::CanonicalWriter w("tandem-team-ack-v1");
  w.u64(static_cast<std::uint64_t>(a.stamp_us));
  w.u64(static_cast<std::uint64_t>(a.seq));
  w.str(a.vehicle);
  w.byte(a.accepted ? 1 : 0);
  w.str(a.reason);
  w.str(a.detail);
  w.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(a.grasp)));
  w.u64(static_cast<std::uint64_t>(a.cycle_received));
  return w.bytes();
}

void sign_team_ack(tandem::lcmt_team_ack& ack, const gains::GainsKey& key) {
  ack.mac = gains::compute_mac(canonical_bytes(ack), key);
  ack.mac_len = static_cast<std::int16_t>(ack.mac.size());
}

bool verify_team_ack(const tandem::lcmt_team_ack& ack, const gains::GainsKey& key) noexcept {
  try {
    return !ack.mac.empty() && gains::check_mac(canonical_bytes(ack), ack.mac, key);
  } catch (...) {  // allocation failure: not authentic
    return false;
  }
}

std::string sent_team_name(const std::string& team) {
  return team + " (sent by tandem-team)";
}

TeamGate::TeamGate(TeamGateConfig config, gains::SequenceStore seq)
    : config_(std::move(config)), seq_(std::move(seq)) {
  if (!config_.key && !config_.allow_unsigned)
    throw schema::ConfigError("team requests: no key for vehicle " + config_.vehicle +
                              " and unsigned requests are not allowed");
}

TeamVerdict TeamGate::check(const void* data, std::size_t size, std::int64_t now_us) {
  TeamVerdict v;
  const auto no = [&v](const char* reason, std::string detail) {
    v.reason = reason;
    v.detail = std::move(detail);
    return v;
  };
  if (size > kMaxTeamToml + 4096) return no("oversize", std::to_string(size) + " bytes");
  {  // the wire first (gains/lcm_wire.hpp): lcm-gen's decoder trusts string lengths
    gains::LcmWire w(data, size);
    std::int16_t mac_len = 0;
    const bool ok = w.skip(8 + 8 + 8) && w.string() && w.string() && w.skip(1) && w.string() && w.string() &&
                    w.skip(8) && w.i16(mac_len) && mac_len >= 0 &&
                    w.skip(static_cast<std::size_t>(mac_len)) && w.at_end();
    if (!ok)
      return no("garbage",
                "not an lcmt_team_task (a length field out of range, a string with a NUL inside, or trailing "
                "bytes)");
  }
  tandem::lcmt_team_task r;
  // LCM's decoder throws length_error on a zero or negative length field
  // (as for lcmt_gains, gains/lcm_codec.cpp): a malformed body, not a crash.
  int used = -1;
  try {
    if (size <= static_cast<std::size_t>(INT_MAX)) used = r.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception&) {
    used = -1;
  }
  if (used != static_cast<int>(size)) return no("garbage", "not an lcmt_team_task (or a bad length field)");
  v.seq = r.seq;
  if (r.toml.size() > kMaxTeamToml)
    return no("oversize", "team file of " + std::to_string(r.toml.size()) + " bytes (allowed: at most " +
                              std::to_string(kMaxTeamToml) + ")");
  if (r.vehicle != config_.vehicle) return no("wrong_vehicle", "addressed to " + r.vehicle);
  if (r.op != static_cast<std::int8_t>(TeamOp::kRun) && r.op != static_cast<std::int8_t>(TeamOp::kStop))
    return no("bad_op", "op " + std::to_string(r.op) + " (allowed: 1 run, 2 stop)");
  v.op = static_cast<TeamOp>(r.op);
  if (r.mac.empty()) {
    if (!config_.allow_unsigned) return no("unsigned", "unsigned request; this vehicle needs its key");
  } else if (!config_.key || !gains::check_mac(canonical_bytes(r), r.mac, *config_.key)) {
    return no("bad_mac", "the MAC does not match this vehicle's key");
  }
  if (r.seq <= seq_.last())
    return no("replayed", "seq " + std::to_string(r.seq) + " not above " + std::to_string(seq_.last()));
  // As for gains: a seq far ahead of the clock would lock out every later request.
  if (r.seq > now_us + config_.max_ahead_us)
    return no("stale", "seq " + std::to_string(r.seq) + " is ahead of this vehicle's clock by more than " +
                           std::to_string(config_.max_ahead_us / 1000) + " ms");
  try {
    seq_.advance(r.seq);  // authenticated: consumed whatever follows
  } catch (const std::exception& e) {
    return no("internal", std::string("the sequence number could not be kept: ") + e.what());
  }
  // Compared without subtracting the stamp (INT64_MIN would overflow).
  if (r.stamp_us < now_us - config_.max_age_us || r.stamp_us > now_us + config_.max_ahead_us)
    return no(
        "stale",
        "sent " +
            std::to_string(static_cast<long long>(std::clamp(
                (static_cast<double>(now_us) - static_cast<double>(r.stamp_us)) / 1000.0, -9e15, 9e15))) +
            " ms ago");
  if (v.op == TeamOp::kStop) return v;
  try {
    v.team = team::load_team_text(sent_team_name(r.team), r.toml);
  } catch (const Error& e) {
    return no("invalid_team", e.what());
  }
  v.grasp = v.team->grasp_of(r.member);
  if (r.member != config_.member || v.grasp < 0)
    return no("no_grasp", "vehicle " + config_.member + " holds no grasp of team " + v.team->name +
                              (r.member != config_.member ? " (the request names " + r.member + ")" : ""));
  if (!std::isfinite(r.start_clock_s) || r.start_clock_s < 0.0)
    return no("bad_start", "start_clock_s " + std::to_string(r.start_clock_s) + " (allowed: finite, >= 0)");
  v.toml = std::move(r.toml);
  v.start_clock_s = r.start_clock_s;
  return v;
}

}  // namespace tandem::side
