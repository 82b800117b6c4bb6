#pragma once
// The whole decision on one decoded gains request, in a fixed order so every
// bad request gets one specific reason: size -> vehicle -> op -> signature ->
// sequence -> age -> values. A refused request changes no gains; an
// authenticated one (even if its values are refused) consumes its sequence
// number, so it cannot be replayed later.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "gains/auth.hpp"
#include "gains/request.hpp"

namespace tandem::gains {

struct GainsLimits {
  std::size_t max_message_bytes = 4096;   ///< encoded request size
  std::size_t max_gains = 32;             ///< name=value pairs per request
  std::size_t max_name_chars = 64;        ///< length of one name
  std::int64_t max_age_us = 10'000'000;   ///< older requests are stale
  std::int64_t max_ahead_us = 2'000'000;  ///< clock skew tolerated into the future
};

struct GainsGateConfig {
  std::string vehicle;
  std::optional<GainsKey> key;  ///< required unless allow_unsigned
  bool allow_unsigned = false;  ///< lab bench only: every ack says so
  GainsLimits limits;
};

class GainsGate {
 public:
  /// @throws ConfigError if there is no key and unsigned requests are not allowed.
  GainsGate(GainsGateConfig config, SequenceStore seq);

  GainsGate(const GainsGate&) = delete;
  GainsGate& operator=(const GainsGate&) = delete;
  GainsGate(GainsGate&&) = default;
  GainsGate& operator=(GainsGate&&) = default;
  ~GainsGate() = default;

  /// Decides on `req` given the running gains and whether the robot moves.
  /// A get request that passes the size/vehicle checks is kOk with next == current.
  [[nodiscard]] GainsVerdict check(const GainsRequest& req, std::int64_t now_us, const GainValues& current,
                                   bool moving);

  [[nodiscard]] const GainsGateConfig& config() const noexcept { return config_; }
  [[nodiscard]] std::int64_t last_seq() const noexcept { return seq_.last(); }

  /// The loud line every ack carries in unsigned mode (empty otherwise).
  [[nodiscard]] std::string warning() const;

 private:
  GainsGateConfig config_;
  SequenceStore seq_;
};

}  // namespace tandem::gains
