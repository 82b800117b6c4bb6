#pragma once
// A team task request (lcmt_team_task, issue 15) as a vehicle's tandem-side
// decides on it, in a fixed order so every bad request gets one reason:
// size -> decode -> vehicle -> op -> signature -> sequence -> age -> (run:)
// the team file's text, checked by the same parser and field table as a
// file on disk -> this vehicle's grasp -> the start time. An authenticated
// request consumes its sequence number even when its team file is refused,
// so it cannot be replayed. Signing is here too (tandem-team).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gains/auth.hpp"
#include "ipc/shm_layout.hpp"
#include "tandem/lcmt_team_ack.hpp"
#include "tandem/lcmt_team_task.hpp"
#include "team/team_file.hpp"

namespace tandem::side {

enum class TeamOp : std::int8_t { kRun = 1, kStop = 2 };

inline constexpr std::size_t kMaxTeamToml = shm::kTeamTomlCapacity;  ///< bytes of a team file in one request

/// Deterministic bytes the MAC covers: every field but the MAC.
[[nodiscard]] std::vector<std::uint8_t> canonical_bytes(const tandem::lcmt_team_task& req);
/// Sets req.mac to crypto_auth(canonical_bytes(req), key).
void sign_team_request(tandem::lcmt_team_task& req, const gains::GainsKey& key);

/// Deterministic bytes an ack's MAC covers: every field but the MAC.
[[nodiscard]] std::vector<std::uint8_t> canonical_bytes(const tandem::lcmt_team_ack& ack);
/// Signs a team ack with the vehicle's key (tandem-side).
void sign_team_ack(tandem::lcmt_team_ack& ack, const gains::GainsKey& key);
/// True if the ack carries a MAC of `key` over its fields (tandem-team).
[[nodiscard]] bool verify_team_ack(const tandem::lcmt_team_ack& ack, const gains::GainsKey& key) noexcept;

struct TeamGateConfig {
  std::string vehicle;  ///< the name this vehicle runs under (the addressee)
  std::string member;   ///< its name in a team file (its grasp)
  std::optional<gains::GainsKey> key;
  bool allow_unsigned = false;
  std::int64_t max_age_us = 10'000'000;
  std::int64_t max_ahead_us = 2'000'000;
};

struct TeamVerdict {
  std::string reason = "ok";  ///< ok, garbage, oversize, wrong_vehicle, bad_op, unsigned, bad_mac,
                              ///< replayed, stale, invalid_team, no_grasp, bad_start
  std::string detail;
  std::int64_t seq = 0;
  TeamOp op = TeamOp::kRun;
  int grasp = -1;
  std::optional<team::TeamFile> team;  ///< kRun and ok: the checked team
  std::string toml;                    ///< kRun and ok: the text, as tandem-rt will parse it again
  double start_clock_s = 0.0;
  [[nodiscard]] bool ok() const noexcept { return reason == "ok"; }
};

class TeamGate {
 public:
  /// @throws schema::ConfigError if there is no key and unsigned requests are not allowed.
  TeamGate(TeamGateConfig config, gains::SequenceStore seq);
  [[nodiscard]] TeamVerdict check(const void* data, std::size_t size, std::int64_t now_us);
  [[nodiscard]] const TeamGateConfig& config() const noexcept { return config_; }

 private:
  TeamGateConfig config_;
  gains::SequenceStore seq_;
};

/// The name a sent team file stands under in messages: "<team> (sent by tandem-team)".
[[nodiscard]] std::string sent_team_name(const std::string& team);

}  // namespace tandem::side
