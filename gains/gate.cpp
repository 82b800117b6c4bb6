#include "gains/gate.hpp"

#include <algorithm>

#include "schema/config_error.hpp"

namespace tandem::gains {

GainsGate::GainsGate(GainsGateConfig config, SequenceStore seq)
    : config_(std::move(config)), seq_(std::move(seq)) {
  if (!config_.key && !config_.allow_unsigned) {
    throw schema::ConfigError("gains: vehicle '" + config_.vehicle +
                              "' has no gains key file and unsigned requests are not allowed");
  }
}

std::string GainsGate::warning() const {
  if (!config_.allow_unsigned) {
    return {};
  }
  return "WARNING: UNSIGNED GAINS ACCEPTED ON VEHICLE " + config_.vehicle +
         " (lab-bench mode; anyone on the network can change the gains)";
}

GainsVerdict GainsGate::check(const GainsRequest& req, std::int64_t now_us, const GainValues& current,
                              bool moving) {
  const auto refuse = [&](GainsReason r, std::string field, std::string detail) {
    return GainsVerdict{r, std::move(field), std::move(detail), current};
  };
  const GainsLimits& lim = config_.limits;
  if (req.names.size() > lim.max_gains || req.values.size() > lim.max_gains) {
    return refuse(GainsReason::kOversize, "",
                  std::to_string(req.names.size()) + " gains, at most " + std::to_string(lim.max_gains));
  }
  for (const std::string& n : req.names) {
    if (n.size() > lim.max_name_chars) {
      return refuse(GainsReason::kOversize, n.substr(0, lim.max_name_chars) + "...",
                    "name longer than " + std::to_string(lim.max_name_chars) + " characters");
    }
  }
  if (req.vehicle != config_.vehicle) {
    return refuse(GainsReason::kWrongVehicle, "",
                  "addressed to '" + req.vehicle + "', this is '" + config_.vehicle + "'");
  }
  if (req.op == static_cast<std::int8_t>(GainsOp::kGet)) {
    return GainsVerdict{GainsReason::kOk, "", "query", current};
  }
  if (req.op != static_cast<std::int8_t>(GainsOp::kSet)) {
    return refuse(GainsReason::kBadOp, "", "op " + std::to_string(req.op) + " (allowed: 0 get, 1 set)");
  }
  if (req.mac.empty()) {
    if (!config_.allow_unsigned) {
      return refuse(GainsReason::kUnsigned, "", "request carries no MAC; sign it with the vehicle's key");
    }
  } else if (!config_.key || !verify_request(req, *config_.key)) {
    return refuse(GainsReason::kBadMac, "", "MAC does not match this vehicle's key");
  }
  if (req.seq <= seq_.last()) {
    return refuse(GainsReason::kReplayed, "",
                  "seq " + std::to_string(req.seq) + " <= last accepted " + std::to_string(seq_.last()));
  }
  // Senders take seq from their clock (µs): one far ahead, once accepted,
  // would refuse every later request, across restarts (INT64_MAX did).
  if (req.seq > now_us + lim.max_ahead_us) {
    return refuse(GainsReason::kStale, "",
                  "seq " + std::to_string(req.seq) + " is ahead of this vehicle's clock (" +
                      std::to_string(now_us) + " us) by more than the " +
                      std::to_string(lim.max_ahead_us / 1000) +
                      " ms of clock skew allowed; take seq from the sending clock (tandem-gains does)");
  }
  if (req.stamp_us < now_us - lim.max_age_us || req.stamp_us > now_us + lim.max_ahead_us) {
    // In double: now - stamp overflows int64 for a stamp near INT64_MIN (found by fuzz_gains_request).
    const double age_ms = (static_cast<double>(now_us) - static_cast<double>(req.stamp_us)) / 1000.0;
    return refuse(GainsReason::kStale, "",
                  "stamp " + std::to_string(static_cast<long long>(std::clamp(age_ms, -9e15, 9e15))) +
                      " ms old (allowed: -" + std::to_string(lim.max_ahead_us / 1000) + ".." +
                      std::to_string(lim.max_age_us / 1000) + " ms)");
  }
  seq_.advance(req.seq);
  return check_gain_values(req, current, moving);
}

}  // namespace tandem::gains
