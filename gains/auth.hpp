#pragma once
// Authentication of gains requests (libsodium crypto_auth, HMAC-SHA512-256):
// one 32-byte key per vehicle in a key file, a MAC over a canonical encoding
// of every request field but the MAC itself, and a per-vehicle monotonic
// sequence number that survives restarts of tandem-side.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gains/request.hpp"

namespace tandem::gains {

inline constexpr std::size_t kGainsKeyBytes = 32;  // crypto_auth_KEYBYTES
inline constexpr std::size_t kGainsMacBytes = 32;  // crypto_auth_BYTES

using GainsKey = std::array<std::uint8_t, kGainsKeyBytes>;

/// A fresh random key (libsodium's CSPRNG).
/// @throws ConfigError if libsodium cannot be initialized.
[[nodiscard]] GainsKey generate_gains_key();

/// Writes `key` as one line of hex, mode 0600, refusing to overwrite an
/// existing file. @throws ConfigError naming the path.
void write_gains_key(const std::filesystem::path& path, const GainsKey& key);

/// Reads a key file written by write_gains_key. Refuses files readable by
/// group or others, and anything but exactly 64 hex digits.
/// @throws ConfigError naming the path and the problem.
[[nodiscard]] GainsKey read_gains_key(const std::filesystem::path& path);

/// Deterministic bytes for a MAC: a domain tag (with its NUL, so it cannot
/// run into a field), then fields, strings length-prefixed, integers and
/// IEEE 754 bits little endian. One per message kind (gains, team task).
class CanonicalWriter {
 public:
  explicit CanonicalWriter(std::string_view tag);
  void u64(std::uint64_t v);
  void f64(double v);
  void str(const std::string& s);
  void byte(std::uint8_t b) { out_.push_back(static_cast<char>(b)); }
  [[nodiscard]] std::vector<std::uint8_t> bytes() const { return {out_.begin(), out_.end()}; }

 private:
  std::string out_;  // GCC 12 mis-reports vector<uint8_t> insert() here (-Wstringop-overflow)
};

/// crypto_auth of `bytes` with `key` (kGainsMacBytes).
[[nodiscard]] std::vector<std::uint8_t> compute_mac(const std::vector<std::uint8_t>& bytes,
                                                    const GainsKey& key);
/// True if `mac` has the right length and matches `bytes` (constant time).
[[nodiscard]] bool check_mac(const std::vector<std::uint8_t>& bytes, const std::vector<std::uint8_t>& mac,
                             const GainsKey& key) noexcept;

/// Deterministic bytes the MAC covers: a domain tag, stamp, seq, vehicle, op
/// and every name=value (IEEE 754 bits, little endian), all length-prefixed.
[[nodiscard]] std::vector<std::uint8_t> canonical_bytes(const GainsRequest& req);

/// Sets req.mac to crypto_auth(canonical_bytes(req), key).
void sign_request(GainsRequest& req, const GainsKey& key);

/// True if req.mac has the right length and matches (constant time).
[[nodiscard]] bool verify_request(const GainsRequest& req, const GainsKey& key) noexcept;

/// The highest sequence number accepted so far, optionally persisted to a
/// file so a restarted tandem-side still refuses old requests.
class SequenceStore {
 public:
  /// Empty path: memory only. @throws ConfigError if the file exists but is unreadable or garbled.
  explicit SequenceStore(std::filesystem::path path = {});

  [[nodiscard]] std::int64_t last() const noexcept { return last_; }

  /// Records `seq` (must be > last()); writes the file atomically.
  /// @throws ConfigError if the file cannot be written.
  void advance(std::int64_t seq);

 private:
  std::filesystem::path path_;
  std::int64_t last_ = 0;
};

}  // namespace tandem::gains
