#include "gains/auth.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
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

}  // namespace

CanonicalWriter::CanonicalWriter(std::string_view tag) : out_(tag) {
  out_.push_back('\0');
}

void CanonicalWriter::u64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) {
    out_.push_back(static_cast<char>(v >> (8 * i)));
  }
}

void CanonicalWriter::f64(double v) {
  u64(std::bit_cast<std::uint64_t>(v));
}

void CanonicalWriter::str(const std::string& s) {
  u64(s.size());
  out_.append(s);
}

std::vector<std::uint8_t> compute_mac(const std::vector<std::uint8_t>& bytes, const GainsKey& key) {
  init_sodium();
  std::vector<std::uint8_t> mac(kGainsMacBytes, 0);
  crypto_auth(mac.data(), bytes.data(), bytes.size(), key.data());
  return mac;
}

bool check_mac(const std::vector<std::uint8_t>& bytes, const std::vector<std::uint8_t>& mac,
               const GainsKey& key) noexcept {
  if (mac.size() != kGainsMacBytes || sodium_init() < 0) {
    return false;
  }
  return crypto_auth_verify(mac.data(), bytes.data(), bytes.size(), key.data()) == 0;
}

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
  CanonicalWriter w("tandem-gains-v1");
  w.u64(static_cast<std::uint64_t>(req.stamp_us));
  w.u64(static_cast<std::uint64_t>(req.seq));
  w.str(req.vehicle);
  w.byte(static_cast<std::uint8_t>(req.op));
  w.u64(req.names.size());
  for (std::size_t i = 0; i < req.names.size(); ++i) {
    w.str(req.names[i]);
    w.u64(i < req.values.size() ? std::bit_cast<std::uint64_t>(req.values[i]) : 0);
  }
  w.u64(req.values.size());
  return w.bytes();
}

void sign_request(GainsRequest& req, const GainsKey& key) {
  req.mac = compute_mac(canonical_bytes(req), key);
}

bool verify_request(const GainsRequest& req, const GainsKey& key) noexcept {
  try {
    return check_mac(canonical_bytes(req), req.mac, key);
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
  // Atomic and durable: a fresh temporary of our own next to the file
  // (mkstemp: O_EXCL, never a link someone left at a fixed ".tmp" name, as
  // /tmp allows in lab mode), fsync, rename over the file, fsync the
  // directory. A power cut leaves the old number or the new one.
  const std::filesystem::path dir =
      path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
  std::string tmpl = (dir / (path_.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw schema::ConfigError(tmpl + ": cannot create the gains sequence file: " + std::strerror(errno));
  const std::string text = std::to_string(seq) + "\n";
  const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                       ::fchmod(fd, 0600) == 0 && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!written || ::rename(tmpl.c_str(), path_.c_str()) != 0) {
    const int e = written ? errno : err;
    ::unlink(tmpl.c_str());
    throw schema::ConfigError(path_.string() + ": cannot write the gains sequence file: " + std::strerror(e));
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace tandem::gains
