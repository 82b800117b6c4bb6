#include "gains/request.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

namespace tandem::gains {

std::string_view reason_name(GainsReason r) noexcept {
  switch (r) {
    case GainsReason::kOk:
      return "ok";
    case GainsReason::kGarbage:
      return "garbage";
    case GainsReason::kTruncated:
      return "truncated";
    case GainsReason::kOversize:
      return "oversize";
    case GainsReason::kWrongVehicle:
      return "wrong_vehicle";
    case GainsReason::kBadOp:
      return "bad_op";
    case GainsReason::kUnsigned:
      return "unsigned";
    case GainsReason::kBadMac:
      return "bad_mac";
    case GainsReason::kReplayed:
      return "replayed";
    case GainsReason::kStale:
      return "stale";
    case GainsReason::kEmpty:
      return "empty";
    case GainsReason::kUnknownField:
      return "unknown_field";
    case GainsReason::kDuplicateField:
      return "duplicate_field";
    case GainsReason::kNotFinite:
      return "not_finite";
    case GainsReason::kOutOfRange:
      return "out_of_range";
    case GainsReason::kRateLimited:
      return "rate_limited";
    case GainsReason::kWhileMoving:
      return "while_moving";
    case GainsReason::kNotApplied:
      return "not_applied";
    case GainsReason::kNoRt:
      return "no_rt";
  }
  return "unknown_reason";
}

bool is_auth_failure(GainsReason r) noexcept {
  return r == GainsReason::kUnsigned || r == GainsReason::kBadMac || r == GainsReason::kReplayed ||
         r == GainsReason::kStale;
}

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

GainsVerdict refuse(GainsReason r, std::string field, std::string detail, const GainValues& current) {
  return GainsVerdict{r, std::move(field), std::move(detail), current};
}

}  // namespace

GainsVerdict check_gain_values(const GainsRequest& req, const GainValues& current, bool moving) {
  if (req.names.size() != req.values.size()) {
    return refuse(GainsReason::kTruncated, "", "names and values differ in length", current);
  }
  if (req.names.empty()) {
    return refuse(GainsReason::kEmpty, "", "a set request must name at least one gain", current);
  }
  GainValues next = current;
  std::array<bool, kNumGains> seen{};
  for (std::size_t k = 0; k < req.names.size(); ++k) {
    const std::string& name = req.names[k];
    const double v = req.values[k];
    const std::optional<std::size_t> idx = find_gain(name);
    if (!idx) {
      return refuse(GainsReason::kUnknownField, name, "not a gain of this vehicle (see docs/lcm.md)",
                    current);
    }
    const GainField& f = kGainFields[*idx];
    if (seen[*idx]) {
      return refuse(GainsReason::kDuplicateField, name, "given more than once", current);
    }
    seen[*idx] = true;
    if (!std::isfinite(v)) {
      return refuse(GainsReason::kNotFinite, name, "value " + fmt(v) + " is not finite", current);
    }
    if (v < f.min || v > f.max) {
      return refuse(
          GainsReason::kOutOfRange, name,
          "value " + fmt(v) + " outside [" + fmt(f.min) + ", " + fmt(f.max) + "] " + std::string(f.unit),
          current);
    }
    const double step = std::fabs(v - current[*idx]);
    if (f.max_step > 0.0 && step > f.max_step) {
      return refuse(GainsReason::kRateLimited, name,
                    "change " + fmt(step) + " exceeds " + fmt(f.max_step) + " " + std::string(f.unit) +
                        " per request (from " + fmt(current[*idx]) + ")",
                    current);
    }
    if (moving && !f.may_change_while_moving && v != current[*idx]) {
      return refuse(GainsReason::kWhileMoving, name, "may only change while the robot is at rest", current);
    }
    next[*idx] = v;
  }
  return GainsVerdict{GainsReason::kOk, "", "", next};
}

}  // namespace tandem::gains
