#pragma once
// A gains request as tandem-side sees it after decoding, the reasons a
// request can be refused, and the whole-request check of its values against
// the gains table. Non-RT code: runs in tandem-side, never in the control
// thread, which only adopts an already validated GainValues.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gains/table.hpp"

namespace tandem::gains {

/// Why a request was refused (or kOk). Values are part of the LCM protocol
/// (lcmt_gains_ack.reason_code): append only, never renumber.
enum class GainsReason : std::int16_t {
  kOk = 0,
  kGarbage = 1,          ///< bytes are not an lcmt_gains (wrong type hash / too short for one)
  kTruncated = 2,        ///< an lcmt_gains header, but the body is short or inconsistent
  kOversize = 3,         ///< message, number of gains or a name longer than allowed
  kWrongVehicle = 4,     ///< addressed to another vehicle
  kBadOp = 5,            ///< op is neither get nor set
  kUnsigned = 6,         ///< no MAC and unsigned requests are not allowed
  kBadMac = 7,           ///< MAC of the wrong length or not matching the key
  kReplayed = 8,         ///< sequence number not above the last authenticated one
  kStale = 9,            ///< time stamp too old (or too far in the future)
  kEmpty = 10,           ///< a set without any gain
  kUnknownField = 11,    ///< name not in the gains table
  kDuplicateField = 12,  ///< the same name twice in one request
  kNotFinite = 13,       ///< NaN or infinity
  kOutOfRange = 14,      ///< outside [min, max] of the table
  kRateLimited = 15,     ///< changes more than max_step in one request
  kWhileMoving = 16,     ///< field may only change at rest, and the robot moves
  kNotApplied = 17,      ///< validated, but the RT thread did not adopt it in time
  kNoRt = 18,            ///< tandem-rt is not running (no shared memory)
};

/// Stable snake_case name, e.g. "out_of_range".
[[nodiscard]] std::string_view reason_name(GainsReason r) noexcept;

/// True for the reasons counted as authentication failures in telemetry.
[[nodiscard]] bool is_auth_failure(GainsReason r) noexcept;

enum class GainsOp : std::int8_t { kGet = 0, kSet = 1 };

struct GainsRequest {
  std::int64_t stamp_us = 0;  ///< CLOCK_REALTIME when sent, µs since epoch
  std::int64_t seq = 0;       ///< per-vehicle monotonic sequence number
  std::string vehicle;
  std::int8_t op = static_cast<std::int8_t>(GainsOp::kSet);
  std::vector<std::string> names;
  std::vector<double> values;     ///< same length as names
  std::vector<std::uint8_t> mac;  ///< empty = unsigned
};

/// Outcome of a check: kOk with the complete next gain set, or the first
/// problem found with the offending field and a one-line detail.
struct GainsVerdict {
  GainsReason reason = GainsReason::kOk;
  std::string field;
  std::string detail;
  GainValues next{};  ///< the gain set to run if reason == kOk

  [[nodiscard]] bool ok() const noexcept { return reason == GainsReason::kOk; }
};

/// Checks every name=value of a set request as a whole against the table:
/// known names, no duplicates, finite, in range, within max_step of `current`,
/// and, while `moving`, only fields that may change while moving. On any
/// problem nothing of the request is taken (next == current).
[[nodiscard]] GainsVerdict check_gain_values(const GainsRequest& req, const GainValues& current, bool moving);

}  // namespace tandem::gains
