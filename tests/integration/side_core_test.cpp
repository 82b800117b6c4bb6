// SideCore over real LCM (loopback multicast in a private network namespace)
// against a test double of tandem-rt: the gains matrix end to end through
// LCM bytes, acks with the applied cycle, decimation, faults and timing.
#include <gtest/gtest.h>
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ipc/shm_layout.hpp"
#include "side/clock.hpp"
#include "side/team_gate.hpp"
#include "tandem/lcmt_team_ack.hpp"
#include "tandem/lcmt_team_task.hpp"

#include "gains/auth.hpp"
#include "gains/lcm_codec.hpp"
#include "side/channels.hpp"
#include "side/side_core.hpp"
#include "tandem/lcmt_fault.hpp"
#include "tests/integration/side_fake_rt.hpp"
#include "tests/integration/side_test_util.hpp"

namespace tandem {
namespace {

using testing::bytes_of;
using testing::Inbox;

class SideCoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(side_lcm_.good()) << "no multicast route (run under tests/integration/side_netns_run.sh)";
    ASSERT_TRUE(client_.good());
    seq_file_ =
        std::filesystem::temp_directory_path() / ("tandem_side_core_" + std::to_string(::getpid()) + ".seq");
    std::filesystem::remove(seq_file_);
    client_.subscribe(side::channel("romeo", "GAINS_ACK"), &Inbox::ack, &in_);
    client_.subscribe(side::channel("romeo", "STATE"), &Inbox::state, &in_);
    client_.subscribe(side::channel("romeo", "FAULT"), &Inbox::fault, &in_);
    client_.subscribe(side::channel("romeo", "TIMING"), &Inbox::timing, &in_);
    client_.subscribe(side::channel("romeo", "TEAM_ACK"), &SideCoreTest::on_team_ack, this);
  }
  void TearDown() override { std::filesystem::remove(seq_file_); }

  void start(int decimation = 1, bool allow_unsigned = false, std::vector<std::string> peers = {},
             bool team = false) {
    gains::GainsGateConfig gc;
    gc.vehicle = "romeo";
    gc.key = key_;
    gc.allow_unsigned = allow_unsigned;
    side::SideConfig sc;
    sc.vehicle = "romeo";
    sc.decimation = decimation;
    sc.team_peers = std::move(peers);
    std::optional<side::TeamGate> tg;
    if (team) {
      side::TeamGateConfig tc;
      tc.vehicle = "romeo";
      tc.member = "romeo";
      tc.key = key_;
      tg.emplace(tc, gains::SequenceStore());
    }
    core_ = std::make_unique<side::SideCore>(
        sc, rt_, side_lcm_, gains::GainsGate(gc, gains::SequenceStore(seq_file_)), std::move(tg));
    side_lcm_.subscribe(side::channel("romeo", "GAINS"), &SideCoreTest::on_gains, this);
  }

  void on_team_ack(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_team_ack* a) {
    team_acks_.push_back(*a);
  }
  std::vector<tandem::lcmt_team_ack> team_acks_;
  /// A team request for romeo, signed with its key unless `sign` is false.
  tandem::lcmt_team_task team_request(std::string toml, std::int8_t op = 1, bool sign = true) {
    tandem::lcmt_team_task r{};
    r.stamp_us = side::realtime_us();
    r.seq = ++seq_;
    r.vehicle = "romeo";
    r.member = "romeo";
    r.op = op;
    r.team = "basket";
    r.toml = std::move(toml);
    r.start_clock_s = 5.0;
    if (sign) side::sign_team_request(r, key_);
    return r;
  }
  /// Hands `r` to the core as received bytes and returns the ack it published.
  tandem::lcmt_team_ack team_exchange(const tandem::lcmt_team_task& r) {
    const std::vector<std::uint8_t> b = gains::encode_lcm(r);
    const std::size_t before = team_acks_.size();
    core_->on_team(b.data(), b.size(), side::realtime_us(), mono_us_);
    for (int i = 0; i < 2000 && team_acks_.size() == before; ++i) {
      mono_us_ += 1000;
      core_->step(side::realtime_us(), mono_us_);  // a handed task is acked with tandem-rt's answer
      client_.handleTimeout(1);
    }
    return team_acks_.size() > before ? team_acks_.back() : tandem::lcmt_team_ack{};
  }
  void on_gains(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    core_->on_gains(rbuf->data, rbuf->data_size, side::realtime_us(), mono_us_);
  }

  // One control cycle of the double, then one side step, then deliver.
  void cycle(int n = 1) {
    for (int i = 0; i < n; ++i) {
      while (side_lcm_.handleTimeout(0) > 0) {
      }
      rt_.run_cycles(1);
      mono_us_ += 1000;
      core_->step(side::realtime_us(), mono_us_);
      while (client_.handleTimeout(0) > 0) {
      }
    }
  }

  // Loopback multicast is not instantaneous: wait until 20 ms pass quietly.
  void settle() {
    while (client_.handleTimeout(20) > 0) {
    }
  }

  // Sends raw bytes and runs cycles until an ack arrives (at most 2 s).
  std::optional<tandem::lcmt_gains_ack> exchange(const std::vector<std::uint8_t>& bytes) {
    const std::size_t before = in_.acks.size();
    client_.publish(side::channel("romeo", "GAINS"), bytes.data(), static_cast<unsigned>(bytes.size()));
    for (int i = 0; i < 2000 && in_.acks.size() == before; ++i) {
      side_lcm_.handleTimeout(1);
      cycle();
    }
    if (in_.acks.size() == before) {
      return std::nullopt;
    }
    return in_.acks.back();
  }

  gains::GainsRequest request(std::vector<std::string> names, std::vector<double> values, bool sign = true) {
    return testing::set_request(std::move(names), std::move(values), ++seq_, sign ? &key_ : nullptr);
  }

  lcm::LCM side_lcm_{std::string(side::kDefaultLcmUrl)};
  lcm::LCM client_{std::string(side::kDefaultLcmUrl)};
  testing::FakeRt rt_;
  gains::GainsKey key_ = gains::generate_gains_key();
  std::filesystem::path seq_file_;
  std::unique_ptr<side::SideCore> core_;
  Inbox in_;
  std::int64_t mono_us_ = 0;
  std::int64_t seq_ = 1000;
};

TEST_F(SideCoreTest, AcceptedGainsAreAckedWithTheCycleTheyTookEffectAndShowInTelemetry) {
  start();
  cycle(5);
  const gains::GainsRequest req = request({"task_kp_ang_1_s2"}, {450.0});
  const auto ack = exchange(bytes_of(req));
  ASSERT_TRUE(ack);
  ASSERT_TRUE(ack->accepted) << ack->reason << " " << ack->field << ": " << ack->detail;
  EXPECT_EQ(ack->seq, req.seq);
  EXPECT_EQ(ack->reason, "ok");
  EXPECT_FALSE(ack->unsigned_mode);
  EXPECT_TRUE(ack->warning.empty());
  EXPECT_TRUE(gains::verify_ack(*ack, key_)) << "signed with the vehicle's key";
  EXPECT_EQ(rt_.gains()[0], 450.0);
  EXPECT_EQ(ack->gains_version, rt_.version());
  // Applied at the first cycle boundary after the request reached the side.
  EXPECT_GT(ack->cycle_applied, ack->cycle_received);
  EXPECT_LE(ack->cycle_applied - ack->cycle_received, 2);
  settle();  // the state of the applied cycle is published right after the ack
  // The state published for the applied cycle runs the new version and gains.
  bool seen = false;
  for (const auto& s : in_.states) {
    if (s.cycle == ack->cycle_applied) {
      seen = true;
      EXPECT_EQ(s.gains_version, ack->gains_version);
      EXPECT_EQ(s.tau_cmd_Nm[0], 450.0);
    }
    if (s.cycle < ack->cycle_applied) {
      EXPECT_LT(s.gains_version, ack->gains_version);
    }
  }
  EXPECT_TRUE(seen);
  EXPECT_EQ(ack->value[0], 450.0);
}

TEST_F(SideCoreTest, GainsMatrixThroughLcm) {
  start();
  cycle(3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Accepted first, so every case below has a higher sequence number.
  const auto good = bytes_of(request({"force_kf"}, {0.25}));
  const auto good_ack = exchange(good);
  ASSERT_TRUE(good_ack && good_ack->accepted);
  struct Case {
    const char* what;
    std::vector<std::uint8_t> bytes;
    const char* reason;
    const char* field;
  };
  std::vector<Case> cases;
  cases.push_back({"NaN", bytes_of(request({"task_kp_lin_1_s2"}, {nan})), "not_finite", "task_kp_lin_1_s2"});
  cases.push_back({"inf", bytes_of(request({"task_kp_lin_1_s2"}, {inf})), "not_finite", "task_kp_lin_1_s2"});
  cases.push_back({"out of range", bytes_of(request({"force_kf"}, {3.0})), "out_of_range", "force_kf"});
  cases.push_back({"unknown", bytes_of(request({"kp"}, {1.0})), "unknown_field", "kp"});
  {
    gains::GainsRequest r = request({"force_kf"}, {0.25}, false);
    r.vehicle = "juliet";
    gains::sign_request(r, key_);
    cases.push_back({"wrong vehicle", bytes_of(r), "wrong_vehicle", ""});
  }
  cases.push_back({"oversize",
                   bytes_of(request(std::vector<std::string>(40, "force_kf"), std::vector<double>(40, 0.2))),
                   "oversize", ""});
  {
    auto b = bytes_of(request({"force_kf"}, {0.25}));
    b.resize(b.size() / 2);
    cases.push_back({"truncated", b, "truncated", ""});
  }
  cases.push_back({"garbage", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}, "garbage", ""});
  {
    gains::GainsRequest r = request({"force_kf"}, {0.25}, false);
    gains::sign_request(r, gains::generate_gains_key());
    cases.push_back({"wrong MAC", bytes_of(r), "bad_mac", ""});
  }
  cases.push_back({"unsigned", bytes_of(request({"force_kf"}, {0.25}, false)), "unsigned", ""});
  {
    gains::GainsRequest r = request({"force_kf"}, {0.25}, false);
    r.stamp_us -= 60'000'000;
    gains::sign_request(r, key_);
    cases.push_back({"old", bytes_of(r), "stale", ""});
  }
  cases.push_back({"replayed", good, "replayed", ""});

  const gains::GainValues before = rt_.gains();
  const std::int64_t version_before = rt_.version();
  for (const Case& c : cases) {
    const auto ack = exchange(c.bytes);
    ASSERT_TRUE(ack) << c.what << ": no ack";
    EXPECT_FALSE(ack->accepted) << c.what;
    EXPECT_EQ(ack->reason, c.reason) << c.what << ": " << ack->detail;
    EXPECT_EQ(ack->field, c.field) << c.what;
    EXPECT_EQ(ack->cycle_applied, -1) << c.what;
    cycle(3);
    EXPECT_EQ(rt_.gains(), before) << c.what << " changed the running gains";
    EXPECT_EQ(rt_.version(), version_before) << c.what << " wrote the mailbox";
  }
  // Telemetry counts the refusals: 12 rejected, 4 of them authentication (bad_mac, unsigned, stale,
  // replayed).
  cycle(1);
  settle();
  ASSERT_FALSE(in_.states.empty());
  EXPECT_EQ(in_.states.back().gains_rejected, 12);
  EXPECT_EQ(in_.states.back().gains_auth_failed, 4);
}

TEST_F(SideCoreTest, UnsignedLabModeSaysSoInEveryAck) {
  start(1, /*allow_unsigned=*/true);
  cycle(2);
  const auto ok = exchange(bytes_of(request({"force_kf"}, {0.25}, false)));
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->accepted);
  EXPECT_TRUE(ok->unsigned_mode);
  EXPECT_NE(ok->warning.find("UNSIGNED"), std::string::npos);
  const auto bad = exchange(bytes_of(request({"force_kf"}, {5.0}, false)));
  ASSERT_TRUE(bad);
  EXPECT_FALSE(bad->accepted);
  EXPECT_TRUE(bad->unsigned_mode);
  EXPECT_NE(bad->warning.find("UNSIGNED"), std::string::npos);
}

TEST_F(SideCoreTest, StuckRtGivesNotAppliedAndDeadRtGivesNoRt) {
  start();
  cycle(2);
  rt_.adopt = false;
  const auto stuck = exchange(bytes_of(request({"force_kf"}, {0.25})));
  ASSERT_TRUE(stuck);
  EXPECT_FALSE(stuck->accepted);
  EXPECT_EQ(stuck->reason, "not_applied");
  rt_.alive = false;
  const auto dead = exchange(bytes_of(request({"force_kf"}, {0.3})));
  ASSERT_TRUE(dead);
  EXPECT_EQ(dead->reason, "no_rt");
}

TEST_F(SideCoreTest, DecimationFaultsAndTiming) {
  start(/*decimation=*/10);
  cycle(100);
  settle();
  ASSERT_EQ(in_.states.size(), 10u);
  for (const auto& s : in_.states) {
    EXPECT_EQ(s.cycle % 10, 0) << s.cycle;
    EXPECT_EQ(s.vehicle, "romeo");
  }
  rt_.fault_bits = (1 << 3);
  cycle(5);
  rt_.fault_bits = (1 << 3) | (1 << 5);
  cycle(5);
  settle();
  ASSERT_EQ(in_.faults.size(), 2u);  // one message per raised bit, not per cycle
  // Decimation keeps every 10th STATE, and the samples whose fault bits
  // changed (101, 106) whatever their cycle: 10 + 2, and 110.
  ASSERT_EQ(in_.states.size(), 13u);
  EXPECT_EQ(in_.states[10].cycle, 101);
  EXPECT_EQ(in_.states[11].cycle, 106);
  EXPECT_EQ(in_.states[12].cycle, 110);
  EXPECT_EQ(in_.faults[0].code, 3);
  EXPECT_EQ(in_.faults[0].cycle, 101);
  EXPECT_EQ(in_.faults[1].code, 5);
  EXPECT_EQ(in_.faults[1].fault_bits, (1 << 3) | (1 << 5));
  // 110 cycles of 1 ms: TIMING at t = 1 ms, 101 ms (10 Hz).
  EXPECT_EQ(in_.timings.size(), 2u);
  ASSERT_FALSE(in_.timings.empty());
  EXPECT_EQ(in_.timings.back().num_phases, 1);
  EXPECT_EQ(in_.timings.back().side_published, 11);  // at 101 ms: 10 decimated + the fault's
}

TEST_F(SideCoreTest, AtRestOnlyGainRefusedWhileMoving) {
  start();
  rt_.dq = 0.5;
  cycle(2);
  const auto ack = exchange(bytes_of(request({"force_filter_Hz"}, {40.0})));
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->reason, "while_moving");
  rt_.dq = 0.0;
  cycle(2);
  const auto ok = exchange(bytes_of(request({"force_filter_Hz"}, {40.0})));
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->accepted) << ok->reason;
}

// Issue 16: right after a tandem-side restart, gains allowed only at rest
// were accepted while the robot moved: "moving" started false, and the
// backlog it drains (up to 4 s old) was taken as the present.
TEST_F(SideCoreTest, AtRestOnlyGainRefusedUntilAFreshSampleShowsRest) {
  start();
  const auto unknown = exchange(bytes_of(request({"force_filter_Hz"}, {40.0})));
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->reason, "while_moving") << "no sample yet: not known to be at rest";
  rt_.dq = 0.5;
  cycle(2);
  rt_.dq = 0.0;
  rt_.run_cycles(500);  // a backlog at rest, 500 cycles behind tandem-rt's now
  core_->step(side::realtime_us(), mono_us_);
  const auto stale = exchange(bytes_of(request({"force_filter_Hz"}, {40.0})));
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->reason, "while_moving") << "old samples at rest say nothing about now";
  for (int i = 0; i < 400; ++i) core_->step(side::realtime_us(), mono_us_);  // drains to the present
  cycle(2);
  const auto ok = exchange(bytes_of(request({"force_filter_Hz"}, {40.0})));
  ASSERT_TRUE(ok);
  EXPECT_TRUE(ok->accepted) << ok->reason;
}

TEST_F(SideCoreTest, BacklogIsPacedNotBurst) {
  start();
  rt_.run_cycles(30);  // a backlog, as after a restart of tandem-side
  core_->step(side::realtime_us(), 1000);
  settle();
  EXPECT_EQ(in_.states.size(), 3u);
  for (int i = 0; i < 20; ++i) {
    core_->step(side::realtime_us(), 2000 + i * 1000);
  }
  settle();
  ASSERT_EQ(in_.states.size(), 30u);  // all of it, in order, over 10 steps
  for (std::size_t i = 0; i < in_.states.size(); ++i) {
    EXPECT_EQ(in_.states[i].cycle, static_cast<std::int64_t>(i + 1));
  }
}

// Issue 16: when tandem-rt exited, tandem-side's last drain published at most
// 3 samples, and decimation could skip the fault's: the fault and safe-stop
// samples were lost. Now the backlog is drained to the end, every change of
// the fault bits is published whatever the decimation, and the last sample too.
TEST_F(SideCoreTest, TheEndOfARunIsPublishedWhateverTheDecimation) {
  start(/*decimation=*/10);
  rt_.run_cycles(95);  // 1..95
  rt_.fault_bits = 1 << 2;
  rt_.run_cycles(1);  // 96: the fault
  rt_.fault_bits = (1 << 2) | (1U << 31);
  rt_.run_cycles(22);  // 97..118: the safe stop
  rt_.alive = false;
  int steps = 0;
  for (std::int64_t mono = 1000; core_->step(side::realtime_us(), mono) > 0; mono += 1000) ++steps;
  core_->publish_last();
  settle();
  EXPECT_EQ(steps, 40) << "118 samples, 3 per step";
  std::vector<std::int64_t> cycles;
  for (const auto& st : in_.states) cycles.push_back(st.cycle);
  // Decimated: 10, 20, ..., 110; the fault bits changed at 96 and 97; the last, 118.
  const std::vector<std::int64_t> expected = {10, 20, 30, 40, 50, 60, 70, 80, 90, 96, 97, 100, 110, 118};
  EXPECT_EQ(cycles, expected);
}

// A team peer's fault stops this vehicle: once, only for the peers named,
// and never for bytes that are not an lcmt_fault.
TEST_F(SideCoreTest, APeersFaultStopsThisVehicleOnce) {
  start(1, false, {"juliet"});
  cycle(3);
  const auto fault_of = [](const std::string& vehicle, int code) {
    tandem::lcmt_fault f{};
    f.vehicle = vehicle;
    f.code = code;
    f.fault_bits = 1 << code;
    f.detail = "drive-silent (bit 2) raised by cycle 8000";
    return gains::encode_lcm(f);
  };
  const std::vector<std::uint8_t> garbage(40, 0xA5);
  core_->on_peer_fault(garbage.data(), garbage.size());
  const auto tybalt = fault_of("tybalt", 2);
  core_->on_peer_fault(tybalt.data(), tybalt.size());
  EXPECT_EQ(rt_.stop_request, 0u) << "not a peer of this team";
  EXPECT_EQ(core_->counters().team_stops, 0);
  const auto juliet = fault_of("juliet", 2);
  core_->on_peer_fault(juliet.data(), juliet.size());
  EXPECT_EQ(rt_.stop_request, static_cast<std::uint32_t>(shm::kStopTeamFault));
  EXPECT_EQ(core_->team_stop_cause(), "juliet: drive-silent (bit 2) raised by cycle 8000");
  core_->on_peer_fault(juliet.data(), juliet.size());
  EXPECT_EQ(core_->counters().team_stops, 1) << "asked once";
}

// A fault is published from tandem-rt's latched bits at once, not when the
// sample that carries it has been drained from a telemetry backlog.
TEST_F(SideCoreTest, AFaultIsPublishedBeforeTheBacklogIsDrained) {
  start();
  rt_.run_cycles(2000);  // 2 s of samples waiting (3 are published per step)
  rt_.fault_bits = 1 << 2;
  rt_.run_cycles(1);
  mono_us_ += 1000;
  core_->step(side::realtime_us(), mono_us_);
  settle();
  ASSERT_EQ(in_.faults.size(), 1u);
  EXPECT_EQ(in_.faults[0].code, 2);
  EXPECT_EQ(in_.faults[0].cycle, 2001) << "tandem-rt's cycle now, not the oldest sample's";
  cycle(700);  // the backlog drains: the same fault is not published again
  settle();
  EXPECT_EQ(in_.faults.size(), 1u);
}

// Team tasks (tandem-team): a signed run with a valid team file is handed to
// tandem-rt with the grasp and the start; each bad request has its reason.
TEST_F(SideCoreTest, TeamTasksAreCheckedThenHandedToTandemRt) {
  start(1, false, {}, true);
  std::stringstream file;
  file << std::ifstream(std::string(TANDEM_SOURCE_DIR) + "/config/teams/basket.toml").rdbuf();
  const std::string toml = file.str();
  ASSERT_FALSE(toml.empty());

  tandem::lcmt_team_ack a = team_exchange(team_request(toml));
  EXPECT_TRUE(a.accepted) << a.reason << ": " << a.detail;
  EXPECT_EQ(a.detail, "handed to the RT thread") << "the ack carries tandem-rt's own answer";
  EXPECT_EQ(a.grasp, 0);
  EXPECT_EQ(rt_.team_version, 1);
  EXPECT_EQ(rt_.team.grasp, 0);
  EXPECT_EQ(rt_.team.start_clock_s, 5.0);
  EXPECT_EQ(std::string(rt_.team.toml.data(), rt_.team.toml_len), toml);
  // Issue 16: the ack is signed with the vehicle's key (anyone on the group
  // could answer "accepted"); a changed field or another key fails.
  EXPECT_TRUE(side::verify_team_ack(a, key_));
  tandem::lcmt_team_ack changed = a;
  changed.accepted = false;
  EXPECT_FALSE(side::verify_team_ack(changed, key_));
  changed = a;
  changed.grasp = 1;
  EXPECT_FALSE(side::verify_team_ack(changed, key_));
  gains::GainsKey other_key = key_;
  other_key[0] ^= 1;
  EXPECT_FALSE(side::verify_team_ack(a, other_key));

  tandem::lcmt_team_task replay = team_request(toml);
  replay.seq = 1;  // below the one accepted
  side::sign_team_request(replay, key_);
  EXPECT_EQ(team_exchange(replay).reason, "replayed");
  tandem::lcmt_team_task forged = team_request(toml);
  forged.start_clock_s = 0.5;  // changed after signing
  const tandem::lcmt_team_ack refused = team_exchange(forged);
  EXPECT_EQ(refused.reason, "bad_mac");
  EXPECT_TRUE(side::verify_team_ack(refused, key_)) << "refusals are signed too";
  EXPECT_EQ(team_exchange(team_request(toml, 1, false)).reason, "unsigned");
  tandem::lcmt_team_task other = team_request(toml);
  other.vehicle = "juliet";
  side::sign_team_request(other, key_);
  EXPECT_EQ(team_exchange(other).reason, "wrong_vehicle");
  a = team_exchange(
      team_request(std::string(toml).replace(toml.find("mass_kg = 4.0"), 13, "mass_kg = -4.0")));
  EXPECT_EQ(a.reason, "invalid_team");
  EXPECT_NE(a.detail.find("basket (sent by tandem-team):"), std::string::npos) << a.detail;
  EXPECT_NE(a.detail.find("object.mass_kg"), std::string::npos) << a.detail;
  std::string no_romeo = toml;
  no_romeo.replace(no_romeo.find("vehicle = \"romeo\""), 17, "vehicle = \"tybalt\"");
  EXPECT_EQ(team_exchange(team_request(no_romeo)).reason, "no_grasp");
  const std::vector<std::uint8_t> garbage(64, 0x5A);
  const std::size_t before_garbage = team_acks_.size();
  core_->on_team(garbage.data(), garbage.size(), side::realtime_us(), mono_us_);
  for (int i = 0; i < 200 && team_acks_.size() == before_garbage; ++i) client_.handleTimeout(10);
  ASSERT_GT(team_acks_.size(), before_garbage);
  EXPECT_EQ(team_acks_.back().reason, "garbage");
  EXPECT_EQ(rt_.team_version, 1) << "nothing the gate refused reached tandem-rt";
  EXPECT_EQ(rt_.stop_request, 0u);

  // A malformed length field (LCM's decoder throws on it): refused, not a crash.
  std::vector<std::uint8_t> bad = gains::encode_lcm(team_request(toml));
  std::fill(bad.begin() + 8, bad.begin() + 40, 0xFF);
  const std::size_t before_bad = team_acks_.size();
  core_->on_team(bad.data(), bad.size(), side::realtime_us(), mono_us_);
  for (int i = 0; i < 200 && team_acks_.size() == before_bad; ++i) client_.handleTimeout(10);
  ASSERT_GT(team_acks_.size(), before_bad);
  EXPECT_EQ(team_acks_.back().reason, "garbage");
  core_->on_peer_fault(bad.data(), bad.size());  // ignored, not a crash

  // tandem-rt refuses (a team task already running): the ack says so.
  rt_.team_accepts = false;
  a = team_exchange(team_request(toml));
  EXPECT_FALSE(a.accepted);
  EXPECT_EQ(a.reason, "refused_by_rt");
  // tandem-rt never answers (it runs a scene): not_adopted after the timeout.
  rt_.team_answers = false;
  a = team_exchange(team_request(toml));
  EXPECT_FALSE(a.accepted);
  EXPECT_EQ(a.reason, "not_adopted") << a.detail;
  rt_.team_answers = true;

  a = team_exchange(team_request("", 2));
  EXPECT_TRUE(a.accepted) << a.reason;
  EXPECT_EQ(rt_.stop_request, static_cast<std::uint32_t>(shm::kStopTeamCommand));
  EXPECT_EQ(core_->counters().team_accepted, 2);
}

}  // namespace
}  // namespace tandem
