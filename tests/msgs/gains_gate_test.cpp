// The gains matrix from raw LCM bytes to a verdict: decoding, size limits,
// vehicle, signature, sequence, age and values. Each bad request must get its
// own reason and leave the running gains unchanged.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "gains/auth.hpp"
#include "gains/gate.hpp"
#include "gains/lcm_codec.hpp"
#include "schema/config_error.hpp"
#include "tandem/lcmt_state.hpp"

namespace tandem::apps {
namespace {

constexpr std::int64_t kNow = 1'800'000'000'000'000;

class GainsGateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("tandem_gains_gate_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    key_ = generate_gains_key();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  GainsGate make_gate(bool allow_unsigned = false, bool with_key = true) {
    GainsGateConfig c;
    c.vehicle = "romeo";
    if (with_key) {
      c.key = key_;
    }
    c.allow_unsigned = allow_unsigned;
    return GainsGate(c, SequenceStore(dir_ / "romeo.seq"));
  }

  GainsRequest request(std::vector<std::string> names, std::vector<double> values, std::int64_t seq = 0) {
    GainsRequest r;
    r.stamp_us = kNow;
    r.seq = seq != 0 ? seq : ++seq_;
    r.vehicle = "romeo";
    r.op = static_cast<std::int8_t>(GainsOp::kSet);
    r.names = std::move(names);
    r.values = std::move(values);
    return r;
  }

  GainsRequest signed_request(std::vector<std::string> names, std::vector<double> values) {
    GainsRequest r = request(std::move(names), std::move(values));
    sign_request(r, key_);
    return r;
  }

  // The full path tandem-side takes: bytes -> decode -> gate.
  GainsVerdict handle(GainsGate& gate, const std::vector<std::uint8_t>& bytes, bool moving = false) {
    const DecodedRequest d = decode_gains_request(bytes.data(), bytes.size(), gate.config().limits);
    if (d.reason != GainsReason::kOk) {
      return GainsVerdict{d.reason, "", d.detail, running_};
    }
    GainsVerdict v = gate.check(d.request, kNow, running_, moving);
    if (v.ok()) {
      running_ = v.next;
    }
    return v;
  }

  static std::vector<std::uint8_t> bytes_of(const GainsRequest& r) { return encode_lcm(to_lcm(r)); }

  std::filesystem::path dir_;
  GainsKey key_{};
  std::int64_t seq_ = 100;
  GainValues running_ = default_gains();
};

TEST_F(GainsGateTest, SignedValidRequestIsAccepted) {
  GainsGate gate = make_gate();
  const GainsVerdict v = handle(gate, bytes_of(signed_request({"task_kv_lin_1_s"}, {45.0})));
  ASSERT_TRUE(v.ok()) << reason_name(v.reason) << ": " << v.detail;
  EXPECT_EQ(running_[*find_gain("task_kv_lin_1_s")], 45.0);
  EXPECT_EQ(gate.last_seq(), seq_);
  EXPECT_TRUE(gate.warning().empty());
}

TEST_F(GainsGateTest, MatrixOfBadRequests) {
  GainsGate gate = make_gate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const GainValues before = running_;

  struct Case {
    const char* what;
    std::vector<std::uint8_t> bytes;
    GainsReason reason;
  };
  std::vector<Case> cases;
  cases.push_back({"NaN", bytes_of(signed_request({"task_kp_lin_1_s2"}, {nan})), GainsReason::kNotFinite});
  cases.push_back({"inf", bytes_of(signed_request({"task_kp_lin_1_s2"}, {inf})), GainsReason::kNotFinite});
  cases.push_back({"out of range", bytes_of(signed_request({"force_kf"}, {5.0})), GainsReason::kOutOfRange});
  cases.push_back(
      {"unknown field", bytes_of(signed_request({"kp_everything"}, {1.0})), GainsReason::kUnknownField});
  {
    GainsRequest r = request({"force_kf"}, {0.25});
    r.vehicle = "juliet";
    sign_request(r, key_);
    cases.push_back({"wrong vehicle", bytes_of(r), GainsReason::kWrongVehicle});
  }
  {
    std::vector<std::string> names(33, "force_kf");
    std::vector<double> values(33, 0.2);
    cases.push_back({"too many gains", bytes_of(signed_request(names, values)), GainsReason::kOversize});
    cases.push_back(
        {"name too long", bytes_of(signed_request({std::string(65, 'k')}, {1.0})), GainsReason::kOversize});
    cases.push_back({"too many bytes", std::vector<std::uint8_t>(5000, 0), GainsReason::kOversize});
  }
  {
    auto b = bytes_of(signed_request({"force_kf"}, {0.25}));
    b.resize(b.size() - 3);
    cases.push_back({"truncated", b, GainsReason::kTruncated});
    auto t = bytes_of(signed_request({"force_kf"}, {0.25}));
    t.push_back(0);
    cases.push_back({"trailing byte", t, GainsReason::kTruncated});
  }
  cases.push_back(
      {"garbage", {0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06}, GainsReason::kGarbage});
  cases.push_back({"empty payload", {}, GainsReason::kGarbage});
  cases.push_back({"another type", encode_lcm(tandem::lcmt_state{}), GainsReason::kGarbage});
  {
    GainsRequest r = signed_request({"force_kf"}, {0.25});
    r.values[0] = 0.3;  // changed after signing
    cases.push_back({"tampered value", bytes_of(r), GainsReason::kBadMac});
    GainsRequest w = request({"force_kf"}, {0.25});
    sign_request(w, generate_gains_key());
    cases.push_back({"wrong key", bytes_of(w), GainsReason::kBadMac});
    GainsRequest s = signed_request({"force_kf"}, {0.25});
    s.mac.resize(16);
    cases.push_back({"short MAC", bytes_of(s), GainsReason::kBadMac});
  }
  cases.push_back({"unsigned", bytes_of(request({"force_kf"}, {0.25})), GainsReason::kUnsigned});
  {
    GainsRequest r = request({"force_kf"}, {0.25});
    r.stamp_us = kNow - 11'000'000;
    sign_request(r, key_);
    cases.push_back({"old", bytes_of(r), GainsReason::kStale});
    GainsRequest f = request({"force_kf"}, {0.25});
    f.stamp_us = kNow + 5'000'000;
    sign_request(f, key_);
    cases.push_back({"from the future", bytes_of(f), GainsReason::kStale});
    GainsRequest o = request({"force_kf"}, {0.25});
    o.op = 7;
    sign_request(o, key_);
    cases.push_back({"bad op", bytes_of(o), GainsReason::kBadOp});
  }
  for (const Case& c : cases) {
    const GainsVerdict v = handle(gate, c.bytes);
    EXPECT_EQ(v.reason, c.reason) << c.what << ": got " << reason_name(v.reason) << " (" << v.detail << ")";
    EXPECT_EQ(running_, before) << c.what << " changed the running gains";
  }
}

TEST_F(GainsGateTest, ReplayedAndOutOfOrderSequencesAreRefused) {
  GainsGate gate = make_gate();
  const auto first = bytes_of(signed_request({"force_kf"}, {0.25}));
  ASSERT_TRUE(handle(gate, first).ok());
  const GainValues after_first = running_;
  EXPECT_EQ(handle(gate, first).reason, GainsReason::kReplayed);
  // An older, never seen, correctly signed request is refused as well.
  GainsRequest older = request({"force_kf"}, {0.3}, seq_ - 1);
  sign_request(older, key_);
  EXPECT_EQ(handle(gate, bytes_of(older)).reason, GainsReason::kReplayed);
  EXPECT_EQ(running_, after_first);
  // An authenticated request with a bad value still consumes its sequence number.
  const auto bad_value = bytes_of(signed_request({"force_kf"}, {9.0}));
  EXPECT_EQ(handle(gate, bad_value).reason, GainsReason::kOutOfRange);
  EXPECT_EQ(handle(gate, bad_value).reason, GainsReason::kReplayed);
}

TEST_F(GainsGateTest, SequenceSurvivesARestartOfTheSideProcess) {
  const auto req = bytes_of(signed_request({"force_kf"}, {0.25}));
  {
    GainsGate gate = make_gate();
    ASSERT_TRUE(handle(gate, req).ok());
  }
  GainsGate restarted = make_gate();
  EXPECT_EQ(restarted.last_seq(), seq_);
  EXPECT_EQ(handle(restarted, req).reason, GainsReason::kReplayed);
}

TEST_F(GainsGateTest, UnsignedModeAcceptsButSaysSoAndStillChecksEverythingElse) {
  GainsGate gate = make_gate(/*allow_unsigned=*/true, /*with_key=*/false);
  const GainsVerdict v = handle(gate, bytes_of(request({"force_kf"}, {0.25})));
  ASSERT_TRUE(v.ok()) << v.detail;
  EXPECT_NE(gate.warning().find("UNSIGNED"), std::string::npos);
  const tandem::lcmt_gains_ack ack = make_ack(gate, seq_, v, running_);
  EXPECT_TRUE(ack.unsigned_mode);
  EXPECT_NE(ack.warning.find("UNSIGNED"), std::string::npos);
  EXPECT_EQ(handle(gate, bytes_of(request({"force_kf"}, {0.25}, seq_))).reason, GainsReason::kReplayed);
  EXPECT_EQ(handle(gate, bytes_of(request({"force_kf"}, {7.0}))).reason, GainsReason::kOutOfRange);
  // Without a key, a signed request cannot be verified: refused, not waved through.
  EXPECT_EQ(handle(gate, bytes_of(signed_request({"force_kf"}, {0.25}))).reason, GainsReason::kBadMac);
}

TEST_F(GainsGateTest, NoKeyAndNoUnsignedModeIsAConfigError) {
  EXPECT_THROW((void)make_gate(false, false), ConfigError);
}

TEST_F(GainsGateTest, GetNeedsNoSignatureAndChangesNothing) {
  GainsGate gate = make_gate();
  GainsRequest r = request({}, {});
  r.op = static_cast<std::int8_t>(GainsOp::kGet);
  const GainsVerdict v = handle(gate, bytes_of(r));
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v.next, running_);
  EXPECT_EQ(gate.last_seq(), 0);
}

TEST_F(GainsGateTest, AckNamesReasonFieldAndRunningGains) {
  GainsGate gate = make_gate();
  const GainsVerdict v = handle(gate, bytes_of(signed_request({"force_kf"}, {5.0})));
  const tandem::lcmt_gains_ack ack = make_ack(gate, seq_, v, running_);
  EXPECT_FALSE(ack.accepted);
  EXPECT_EQ(ack.reason, "out_of_range");
  EXPECT_EQ(ack.reason_code, static_cast<std::int16_t>(GainsReason::kOutOfRange));
  EXPECT_EQ(ack.field, "force_kf");
  EXPECT_EQ(ack.num_gains, static_cast<std::int16_t>(kNumGains));
  EXPECT_EQ(ack.value[*find_gain("force_kf")], 0.2);
  EXPECT_FALSE(ack.unsigned_mode);
  EXPECT_TRUE(ack.warning.empty());
}

// Every prefix and many random corruptions of a valid message must decode to
// a reason, never crash or read out of bounds (run under ASan in debug).
TEST_F(GainsGateTest, CorruptedBytesNeverCrashTheDecoder) {
  GainsGate gate = make_gate();
  const auto good = bytes_of(signed_request({"force_kf", "task_kp_lin_1_s2"}, {0.25, 410.0}));
  for (std::size_t n = 0; n < good.size(); ++n) {
    std::vector<std::uint8_t> prefix(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    const GainsReason r = handle(gate, prefix).reason;
    EXPECT_TRUE(r == GainsReason::kTruncated || r == GainsReason::kGarbage) << n << ": " << reason_name(r);
  }
  std::mt19937 rng(12345);
  int refused = 0;
  for (int i = 0; i < 3000; ++i) {
    std::vector<std::uint8_t> b = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) {
      b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
    }
    const GainsVerdict v = handle(gate, b);
    refused += v.ok() ? 0 : 1;
  }
  // A corrupted signed request may only pass if the corruption hit nothing
  // the MAC covers (e.g. the same byte written back); it must almost never pass.
  EXPECT_GE(refused, 2990);
}

TEST(GainsKeyFile, RoundTripPermissionsAndGarbage) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("tandem_gains_key_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "romeo.key";
  const GainsKey k = generate_gains_key();
  write_gains_key(path, k);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(read_gains_key(path), k);
  EXPECT_THROW(write_gains_key(path, k), ConfigError);  // never overwrites a key

  std::filesystem::permissions(path, std::filesystem::perms::group_read, std::filesystem::perm_options::add);
  EXPECT_THROW((void)read_gains_key(path), ConfigError);

  const auto bad = dir / "bad.key";
  {
    std::ofstream f(bad);
    f << "0123xyz\n";
  }
  std::filesystem::permissions(bad, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_THROW((void)read_gains_key(bad), ConfigError);
  EXPECT_THROW((void)read_gains_key(dir / "missing.key"), ConfigError);
  std::filesystem::remove_all(dir);
}

TEST(GainsAuth, MacCoversEveryField) {
  const GainsKey k = generate_gains_key();
  GainsRequest r;
  r.stamp_us = kNow;
  r.seq = 5;
  r.vehicle = "romeo";
  r.names = {"force_kf"};
  r.values = {0.25};
  sign_request(r, k);
  ASSERT_TRUE(verify_request(r, k));
  auto mutate = [&](auto f) {
    GainsRequest m = r;
    f(m);
    return verify_request(m, k);
  };
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.stamp_us += 1; }));
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.seq += 1; }));
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.vehicle = "romeO"; }));
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.op = 0; }));
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.names[0] = "force_kG"; }));
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.values[0] = std::nextafter(0.25, 1.0); }));
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.mac[31] ^= 1; }));
  EXPECT_FALSE(mutate([](GainsRequest& m) { m.mac.clear(); }));
}

}  // namespace
}  // namespace tandem::apps
