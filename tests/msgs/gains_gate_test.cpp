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
#include "tandem/lcmt_gains_ack.hpp"
#include "tandem/lcmt_state.hpp"

namespace tandem {
namespace {

constexpr std::int64_t kNow = 1'800'000'000'000'000;

class GainsGateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("tandem_gains_gate_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    key_ = gains::generate_gains_key();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  gains::GainsGate make_gate(bool allow_unsigned = false, bool with_key = true) {
    gains::GainsGateConfig c;
    c.vehicle = "romeo";
    if (with_key) {
      c.key = key_;
    }
    c.allow_unsigned = allow_unsigned;
    return gains::GainsGate(c, gains::SequenceStore(dir_ / "romeo.seq"));
  }

  gains::GainsRequest request(std::vector<std::string> names, std::vector<double> values,
                              std::int64_t seq = 0) {
    gains::GainsRequest r;
    r.stamp_us = kNow;
    r.seq = seq != 0 ? seq : ++seq_;
    r.vehicle = "romeo";
    r.op = static_cast<std::int8_t>(gains::GainsOp::kSet);
    r.names = std::move(names);
    r.values = std::move(values);
    return r;
  }

  gains::GainsRequest signed_request(std::vector<std::string> names, std::vector<double> values) {
    gains::GainsRequest r = request(std::move(names), std::move(values));
    gains::sign_request(r, key_);
    return r;
  }

  // The full path tandem-side takes: bytes -> decode -> gate.
  gains::GainsVerdict handle(gains::GainsGate& gate, const std::vector<std::uint8_t>& bytes,
                             bool moving = false) {
    const gains::DecodedRequest d =
        gains::decode_gains_request(bytes.data(), bytes.size(), gate.config().limits);
    if (d.reason != gains::GainsReason::kOk) {
      return gains::GainsVerdict{d.reason, "", d.detail, running_};
    }
    gains::GainsVerdict v = gate.check(d.request, kNow, running_, moving);
    if (v.ok()) {
      running_ = v.next;
    }
    return v;
  }

  static std::vector<std::uint8_t> bytes_of(const gains::GainsRequest& r) {
    return gains::encode_lcm(gains::to_lcm(r));
  }

  std::filesystem::path dir_;
  gains::GainsKey key_{};
  std::int64_t seq_ = 100;
  gains::GainValues running_ = gains::default_gains();
};

TEST_F(GainsGateTest, SignedValidRequestIsAccepted) {
  gains::GainsGate gate = make_gate();
  const gains::GainsVerdict v = handle(gate, bytes_of(signed_request({"task_kv_lin_1_s"}, {45.0})));
  ASSERT_TRUE(v.ok()) << gains::reason_name(v.reason) << ": " << v.detail;
  EXPECT_EQ(running_[*gains::find_gain("task_kv_lin_1_s")], 45.0);
  EXPECT_EQ(gate.last_seq(), seq_);
  EXPECT_TRUE(gate.warning().empty());
}

TEST_F(GainsGateTest, MatrixOfBadRequests) {
  gains::GainsGate gate = make_gate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const gains::GainValues before = running_;

  struct Case {
    const char* what;
    std::vector<std::uint8_t> bytes;
    gains::GainsReason reason;
  };
  std::vector<Case> cases;
  cases.push_back(
      {"NaN", bytes_of(signed_request({"task_kp_lin_1_s2"}, {nan})), gains::GainsReason::kNotFinite});
  cases.push_back(
      {"inf", bytes_of(signed_request({"task_kp_lin_1_s2"}, {inf})), gains::GainsReason::kNotFinite});
  cases.push_back(
      {"out of range", bytes_of(signed_request({"force_kf"}, {5.0})), gains::GainsReason::kOutOfRange});
  cases.push_back({"unknown field", bytes_of(signed_request({"kp_everything"}, {1.0})),
                   gains::GainsReason::kUnknownField});
  {
    gains::GainsRequest r = request({"force_kf"}, {0.25});
    r.vehicle = "juliet";
    gains::sign_request(r, key_);
    cases.push_back({"wrong vehicle", bytes_of(r), gains::GainsReason::kWrongVehicle});
  }
  {
    std::vector<std::string> names(33, "force_kf");
    std::vector<double> values(33, 0.2);
    cases.push_back(
        {"too many gains", bytes_of(signed_request(names, values)), gains::GainsReason::kOversize});
    cases.push_back({"name too long", bytes_of(signed_request({std::string(65, 'k')}, {1.0})),
                     gains::GainsReason::kOversize});
    cases.push_back({"too many bytes", std::vector<std::uint8_t>(5000, 0), gains::GainsReason::kOversize});
  }
  {
    auto b = bytes_of(signed_request({"force_kf"}, {0.25}));
    b.resize(b.size() - 3);
    cases.push_back({"truncated", b, gains::GainsReason::kTruncated});
    auto t = bytes_of(signed_request({"force_kf"}, {0.25}));
    t.push_back(0);
    cases.push_back({"trailing byte", t, gains::GainsReason::kTruncated});
  }
  cases.push_back({"garbage",
                   {0xde, 0xad, 0xbe, 0xef, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06},
                   gains::GainsReason::kGarbage});
  cases.push_back({"empty payload", {}, gains::GainsReason::kGarbage});
  cases.push_back({"another type", gains::encode_lcm(tandem::lcmt_state{}), gains::GainsReason::kGarbage});
  {
    gains::GainsRequest r = signed_request({"force_kf"}, {0.25});
    r.values[0] = 0.3;  // changed after signing
    cases.push_back({"tampered value", bytes_of(r), gains::GainsReason::kBadMac});
    gains::GainsRequest w = request({"force_kf"}, {0.25});
    gains::sign_request(w, gains::generate_gains_key());
    cases.push_back({"wrong key", bytes_of(w), gains::GainsReason::kBadMac});
    gains::GainsRequest s = signed_request({"force_kf"}, {0.25});
    s.mac.resize(16);
    cases.push_back({"short MAC", bytes_of(s), gains::GainsReason::kBadMac});
  }
  cases.push_back({"unsigned", bytes_of(request({"force_kf"}, {0.25})), gains::GainsReason::kUnsigned});
  {
    gains::GainsRequest r = request({"force_kf"}, {0.25});
    r.stamp_us = kNow - 11'000'000;
    gains::sign_request(r, key_);
    cases.push_back({"old", bytes_of(r), gains::GainsReason::kStale});
    gains::GainsRequest f = request({"force_kf"}, {0.25});
    f.stamp_us = kNow + 5'000'000;
    gains::sign_request(f, key_);
    cases.push_back({"from the future", bytes_of(f), gains::GainsReason::kStale});
    gains::GainsRequest o = request({"force_kf"}, {0.25});
    o.op = 7;
    gains::sign_request(o, key_);
    cases.push_back({"bad op", bytes_of(o), gains::GainsReason::kBadOp});
  }
  for (const Case& c : cases) {
    const gains::GainsVerdict v = handle(gate, c.bytes);
    EXPECT_EQ(v.reason, c.reason) << c.what << ": got " << gains::reason_name(v.reason) << " (" << v.detail
                                  << ")";
    EXPECT_EQ(running_, before) << c.what << " changed the running gains";
  }
}

TEST_F(GainsGateTest, ReplayedAndOutOfOrderSequencesAreRefused) {
  gains::GainsGate gate = make_gate();
  const auto first = bytes_of(signed_request({"force_kf"}, {0.25}));
  ASSERT_TRUE(handle(gate, first).ok());
  const gains::GainValues after_first = running_;
  EXPECT_EQ(handle(gate, first).reason, gains::GainsReason::kReplayed);
  // An older, never seen, correctly signed request is refused as well.
  gains::GainsRequest older = request({"force_kf"}, {0.3}, seq_ - 1);
  gains::sign_request(older, key_);
  EXPECT_EQ(handle(gate, bytes_of(older)).reason, gains::GainsReason::kReplayed);
  EXPECT_EQ(running_, after_first);
  // An authenticated request with a bad value still consumes its sequence number.
  const auto bad_value = bytes_of(signed_request({"force_kf"}, {9.0}));
  EXPECT_EQ(handle(gate, bad_value).reason, gains::GainsReason::kOutOfRange);
  EXPECT_EQ(handle(gate, bad_value).reason, gains::GainsReason::kReplayed);
}

TEST_F(GainsGateTest, SequenceSurvivesARestartOfTheSideProcess) {
  const auto req = bytes_of(signed_request({"force_kf"}, {0.25}));
  {
    gains::GainsGate gate = make_gate();
    ASSERT_TRUE(handle(gate, req).ok());
  }
  gains::GainsGate restarted = make_gate();
  EXPECT_EQ(restarted.last_seq(), seq_);
  EXPECT_EQ(handle(restarted, req).reason, gains::GainsReason::kReplayed);
}

// Issue 16: one signed request with seq = INT64_MAX locked out every later
// request, across restarts. seq is now bounded by the clock skew allowed.
TEST_F(GainsGateTest, ASeqAheadOfTheClockIsRefusedAndLocksNothingOut) {
  gains::GainsGate gate = make_gate();
  for (const std::int64_t far : {std::numeric_limits<std::int64_t>::max(), kNow + 2'000'001}) {
    gains::GainsRequest r = request({"force_kf"}, {0.25}, far);
    gains::sign_request(r, key_);
    const gains::GainsVerdict v = handle(gate, bytes_of(r));
    EXPECT_EQ(v.reason, gains::GainsReason::kStale) << far;
    EXPECT_NE(v.detail.find("ahead of this vehicle's clock"), std::string::npos) << v.detail;
  }
  gains::GainsRequest edge = request({"force_kf"}, {0.25}, kNow + 2'000'000);  // within the skew
  gains::sign_request(edge, key_);
  EXPECT_TRUE(handle(gate, bytes_of(edge)).ok());
  gains::GainsRequest next = request({"force_kf"}, {0.3}, kNow + 2'000'000 + 1);
  gains::sign_request(next, key_);
  EXPECT_EQ(handle(gate, bytes_of(next)).reason, gains::GainsReason::kStale)
      << "still bounded by the clock, not by the last seq";
}

// The sequence file went through a fixed "<file>.tmp" (in lab mode a
// symlink-following path in /tmp) without fsync. A link planted at that
// name is now left alone, and no temporary is left behind.
TEST_F(GainsGateTest, TheSequenceFileIsNotWrittenThroughAPlantedLink) {
  const std::filesystem::path victim = dir_ / "victim";
  { std::ofstream(victim) << "precious\n"; }
  std::filesystem::create_symlink(victim, dir_ / "romeo.seq.tmp");
  gains::GainsGate gate = make_gate();
  ASSERT_TRUE(handle(gate, bytes_of(signed_request({"force_kf"}, {0.25}))).ok());
  std::string text;
  std::getline(std::ifstream(victim), text);
  EXPECT_EQ(text, "precious");
  std::int64_t stored = 0;
  std::ifstream(dir_ / "romeo.seq") >> stored;
  EXPECT_EQ(stored, seq_);
  struct stat st {};
  ASSERT_EQ(::stat((dir_ / "romeo.seq").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 3) << "victim, the link, romeo.seq: no temporary left";
}

TEST_F(GainsGateTest, UnsignedModeAcceptsButSaysSoAndStillChecksEverythingElse) {
  gains::GainsGate gate = make_gate(/*allow_unsigned=*/true, /*with_key=*/false);
  const gains::GainsVerdict v = handle(gate, bytes_of(request({"force_kf"}, {0.25})));
  ASSERT_TRUE(v.ok()) << v.detail;
  EXPECT_NE(gate.warning().find("UNSIGNED"), std::string::npos);
  const tandem::lcmt_gains_ack ack = gains::make_ack(gate, seq_, v, running_);
  EXPECT_TRUE(ack.unsigned_mode);
  EXPECT_NE(ack.warning.find("UNSIGNED"), std::string::npos);
  EXPECT_EQ(handle(gate, bytes_of(request({"force_kf"}, {0.25}, seq_))).reason,
            gains::GainsReason::kReplayed);
  EXPECT_EQ(handle(gate, bytes_of(request({"force_kf"}, {7.0}))).reason, gains::GainsReason::kOutOfRange);
  // Without a key, a signed request cannot be verified: refused, not waved through.
  EXPECT_EQ(handle(gate, bytes_of(signed_request({"force_kf"}, {0.25}))).reason, gains::GainsReason::kBadMac);
}

TEST_F(GainsGateTest, NoKeyAndNoUnsignedModeIsAConfigError) {
  EXPECT_THROW((void)make_gate(false, false), schema::ConfigError);
}

TEST_F(GainsGateTest, GetNeedsNoSignatureAndChangesNothing) {
  gains::GainsGate gate = make_gate();
  gains::GainsRequest r = request({}, {});
  r.op = static_cast<std::int8_t>(gains::GainsOp::kGet);
  const gains::GainsVerdict v = handle(gate, bytes_of(r));
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v.next, running_);
  EXPECT_EQ(gate.last_seq(), 0);
}

TEST_F(GainsGateTest, AckNamesReasonFieldAndRunningGains) {
  gains::GainsGate gate = make_gate();
  const gains::GainsVerdict v = handle(gate, bytes_of(signed_request({"force_kf"}, {5.0})));
  const tandem::lcmt_gains_ack ack = gains::make_ack(gate, seq_, v, running_);
  EXPECT_FALSE(ack.accepted);
  EXPECT_EQ(ack.reason, "out_of_range");
  EXPECT_EQ(ack.reason_code, static_cast<std::int16_t>(gains::GainsReason::kOutOfRange));
  EXPECT_EQ(ack.field, "force_kf");
  EXPECT_EQ(ack.num_gains, static_cast<std::int16_t>(gains::kNumGains));
  EXPECT_EQ(ack.value[*gains::find_gain("force_kf")], 0.2);
  EXPECT_FALSE(ack.unsigned_mode);
  EXPECT_TRUE(ack.warning.empty());
}

// Every prefix and many random corruptions of a valid message must decode to
// a reason, never crash or read out of bounds (run under ASan in debug).
TEST_F(GainsGateTest, CorruptedBytesNeverCrashTheDecoder) {
  gains::GainsGate gate = make_gate();
  const auto good = bytes_of(signed_request({"force_kf", "task_kp_lin_1_s2"}, {0.25, 410.0}));
  for (std::size_t n = 0; n < good.size(); ++n) {
    std::vector<std::uint8_t> prefix(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    const gains::GainsReason r = handle(gate, prefix).reason;
    EXPECT_TRUE(r == gains::GainsReason::kTruncated || r == gains::GainsReason::kGarbage)
        << n << ": " << gains::reason_name(r);
  }
  std::mt19937 rng(12345);
  int refused = 0;
  for (int i = 0; i < 3000; ++i) {
    std::vector<std::uint8_t> b = good;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) {
      b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
    }
    const gains::GainsVerdict v = handle(gate, b);
    refused += v.ok() ? 0 : 1;
  }
  // A corrupted signed request may only pass if the corruption hit nothing
  // the MAC covers (e.g. the same byte written back); it must almost never pass.
  EXPECT_GE(refused, 2990);
}

// Found by fuzz_gains_request (issue 16). (1) A string length of INT32_MIN
// passed lcm-gen's bounds check and overflowed; (2) a name with a NUL inside
// was echoed in the ack, which LCM encodes only up to the NUL while
// counting its whole size: tandem-side published uninitialized heap bytes,
// before any authentication; (3) a stamp of INT64_MIN overflowed the age.
TEST_F(GainsGateTest, MalformedStringsAndExtremeStampsAreRefusedCleanly) {
  gains::GainsGate gate = make_gate();
  std::vector<std::uint8_t> b = bytes_of(signed_request({"force_kf"}, {0.25}));
  // The vehicle string's length field follows hash, stamp and seq.
  std::vector<std::uint8_t> neg = b;
  neg[24] = 0x80;
  neg[25] = neg[26] = neg[27] = 0x00;
  EXPECT_EQ(handle(gate, neg).reason, gains::GainsReason::kTruncated);
  gains::GainsRequest nul = request({std::string("force_kf\0BBBB", 13)}, {0.25});
  gains::sign_request(nul, key_);
  const gains::GainsVerdict v = handle(gate, bytes_of(nul));
  EXPECT_EQ(v.reason, gains::GainsReason::kTruncated);
  EXPECT_EQ(v.field.find('\0'), std::string::npos);
  gains::GainsRequest far = request({"force_kf"}, {0.25});
  far.stamp_us = std::numeric_limits<std::int64_t>::min();
  gains::sign_request(far, key_);
  const gains::GainsVerdict old = handle(gate, bytes_of(far));  // UBSan in the debug build, before
  EXPECT_EQ(old.reason, gains::GainsReason::kStale);
  // make_ack's MAC fields are set (LCM types have no initializers): an
  // unsigned ack encodes to exactly its declared size.
  tandem::lcmt_gains_ack a = gains::make_ack(gate, 1, v, running_);
  EXPECT_EQ(a.mac_len, 0);
  EXPECT_EQ(gains::encode_lcm(a).size(), static_cast<std::size_t>(a.getEncodedSize()));
}

TEST(GainsKeyFile, RoundTripPermissionsAndGarbage) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("tandem_gains_key_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "romeo.key";
  const gains::GainsKey k = gains::generate_gains_key();
  gains::write_gains_key(path, k);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(gains::read_gains_key(path), k);
  EXPECT_THROW(gains::write_gains_key(path, k), schema::ConfigError);  // never overwrites a key

  std::filesystem::permissions(path, std::filesystem::perms::group_read, std::filesystem::perm_options::add);
  EXPECT_THROW((void)gains::read_gains_key(path), schema::ConfigError);

  const auto bad = dir / "bad.key";
  {
    std::ofstream f(bad);
    f << "0123xyz\n";
  }
  std::filesystem::permissions(bad, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  EXPECT_THROW((void)gains::read_gains_key(bad), schema::ConfigError);
  EXPECT_THROW((void)gains::read_gains_key(dir / "missing.key"), schema::ConfigError);
  std::filesystem::remove_all(dir);
}

// Issue 16: acks were not authenticated. sign_ack / verify_ack: any change
// of the ack, another key, or no MAC fails.
TEST(GainsAuth, AnAckVerifiesOnlyUntouchedAndWithItsKey) {
  const gains::GainsKey key = gains::generate_gains_key();
  tandem::lcmt_gains_ack ack{};
  ack.stamp_us = kNow;
  ack.seq = 42;
  ack.vehicle = "romeo";
  ack.accepted = false;
  ack.reason = "out_of_range";
  ack.num_gains = 1;
  ack.name = {"force_kf"};
  ack.value = {0.2};
  EXPECT_FALSE(gains::verify_ack(ack, key)) << "no MAC";
  gains::sign_ack(ack, key);
  EXPECT_EQ(ack.mac_len, 32);
  EXPECT_TRUE(gains::verify_ack(ack, key));
  EXPECT_FALSE(gains::verify_ack(ack, gains::generate_gains_key())) << "another key";
  auto tampered = [&](auto change) {
    tandem::lcmt_gains_ack t = ack;
    change(t);
    return gains::verify_ack(t, key);
  };
  EXPECT_FALSE(tampered([](auto& t) { t.accepted = true; }));
  EXPECT_FALSE(tampered([](auto& t) { t.seq = 43; }));
  EXPECT_FALSE(tampered([](auto& t) { t.value[0] = 0.3; }));
  EXPECT_FALSE(tampered([](auto& t) { t.detail = "x"; }));
  EXPECT_FALSE(tampered([](auto& t) { t.mac[0] ^= 1; }));
  // Survives the wire: encoded, decoded, still verifies.
  const std::vector<std::uint8_t> wire = gains::encode_lcm(ack);
  tandem::lcmt_gains_ack back;
  ASSERT_GT(back.decode(wire.data(), 0, static_cast<int>(wire.size())), 0);
  EXPECT_TRUE(gains::verify_ack(back, key));
}

TEST(GainsAuth, MacCoversEveryField) {
  const gains::GainsKey k = gains::generate_gains_key();
  gains::GainsRequest r;
  r.stamp_us = kNow;
  r.seq = 5;
  r.vehicle = "romeo";
  r.names = {"force_kf"};
  r.values = {0.25};
  gains::sign_request(r, k);
  ASSERT_TRUE(gains::verify_request(r, k));
  auto mutate = [&](auto f) {
    gains::GainsRequest m = r;
    f(m);
    return gains::verify_request(m, k);
  };
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.stamp_us += 1; }));
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.seq += 1; }));
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.vehicle = "romeO"; }));
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.op = 0; }));
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.names[0] = "force_kG"; }));
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.values[0] = std::nextafter(0.25, 1.0); }));
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.mac[31] ^= 1; }));
  EXPECT_FALSE(mutate([](gains::GainsRequest& m) { m.mac.clear(); }));
}

}  // namespace
}  // namespace tandem
