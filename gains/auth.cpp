#include "gains/auth.hpp"

#include <sodium.h>
#include <sys/stat.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "schema/config_error.hpp"

namespace tandem::gains {

static_assert(kGainsKeyBytes == crypto_auth_KEYBYTES);
static_assert(kGainsMacBytes == crypto_auth_BYTES);

namespace {

void init_sodium() {
  if (sodium_init() < 0) {
    throw schema::ConfigError("libsodium: sodium_init failed");
  }
}

// Built in a std::string: GCC 12 mis-reports vector<uint8_t> insert() and
// indexing here (-Wstringop-overflow, -Wnull-dereference).
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    out.push_back(static_cast<char>(v >> (8 * i)));
  }
}

void put_str(std::string& out, const std::string& s) {
  put_u64(out, s.size());
  out.append(s);
}

}  // namespace

GainsKey generate_gains_key() {
  init_sodium();
  GainsKey key{};
  crypto_auth_keygen(key.data());
  return key;
}

void write_gains_key(const std::filesystem::path& path, const GainsKey& key) {
  if (std::filesystem::exists(path)) {
    throw schema::ConfigError(path.string() + ": key file exists; refusing to overwrite (delete it first)");
  }
  std::array<char, 2 * kGainsKeyBytes + 1> hex{};
  sodium_bin2hex(hex.data(), hex.size(), key.data(), key.size());
  const mode_t old_mask = ::umask(077);
  std::ofstream f(path);
  ::umask(old_mask);
  f << hex.data() << '\n';
  f.close();
  if (!f) {
    throw schema::ConfigError(path.string() + ": cannot write key file");
  }
  std::filesystem::permissions(path,
                               std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
}

GainsKey read_gains_key(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw schema::ConfigError(path.string() +
                              ": gains key file not found (create it with `tandem-gains keygen`)");
  }
  if ((st.st_mode & 077) != 0) {
    throw schema::ConfigError(path.string() +
                              ": gains key file is readable by group or others (chmod 600 it)");
  }
  std::ifstream f(path);
  std::string text;
  f >> text;
  GainsKey key{};
  std::size_t len = 0;
  if (text.size() != 2 * kGainsKeyBytes ||
      sodium_hex2bin(key.data(), key.size(), text.data(), text.size(), nullptr, &len, nullptr) != 0 ||
      len != kGainsKeyBytes) {
    throw schema::ConfigError(path.string() + ": gains key file must hold exactly 64 hex digits");
  }
  return key;
}

std::vector<std::uint8_t> canonical_bytes(const GainsRequest& req) {
  std::string out("tandem-gains-v1",
                  sizeof "tandem-gains-v1");  // with its NUL: the tag cannot run into a field
  put_u64(out, static_cast<std::uint64_t>(req.stamp_us));
  put_u64(out, static_cast<std::uint64_t>(req.seq));
  put_str(out, req.vehicle);
  out.push_back(static_cast<char>(req.op));
  put_u64(out, req.names.size());
  for (std::size_t i = 0; i < req.names.size(); ++i) {
    put_str(out, req.names[i]);
    put_u64(out, i < req.values.size() ? std::bit_cast<std::uint64_t>(req.values[i]) : 0);
  }
  put_u64(out, req.values.size());
  return {out.begin(), out.end()};
}

void sign_request(GainsRequest& req, const GainsKey& key) {
  init_sodium();
  const std::vector<std::uint8_t> bytes = canonical_bytes(req);
  req.mac.assign(kGainsMacBytes, 0);
  crypto_auth(req.mac.data(), bytes.data(), bytes.size(), key.data());
}

bool verify_request(const GainsRequest& req, const GainsKey& key) noexcept {
  if (req.mac.size() != kGainsMacBytes || sodium_init() < 0) {
    return false;
  }
  try {
    const std::vector<std::uint8_t> bytes = canonical_bytes(req);
    return crypto_auth_verify(req.mac.data(), bytes.data(), bytes.size(), key.data()) == 0;
  } catch (...) {  // allocation failure: refuse rather than accept
    return false;
  }
}

SequenceStore::SequenceStore(std::filesystem::path path) : path_(std::move(path)) {
  if (path_.empty() || !std::filesystem::exists(path_)) {
    return;
  }
  std::ifstream f(path_);
  long long v = 0;
  if (!(f >> v) || v < 0) {
    throw schema::ConfigError(path_.string() +
                              ": gains sequence file is garbled (expected one non-negative integer)");
  }
  last_ = v;
}

void SequenceStore::advance(std::int64_t seq) {
  last_ = seq;
  if (path_.empty()) {
    return;
  }
  const std::filesystem::path tmp = path_.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << seq << '\n';
    f.flush();
    if (!f) {
      throw schema::ConfigError(tmp.string() + ": cannot write gains sequence file");
    }
  }
  std::filesystem::rename(tmp, path_);
}

}  // namespace tandem::gains
