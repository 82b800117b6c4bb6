// The gains matrix end to end: the real tandem-rt (null bus, 1 kHz) and
// tandem-side processes, requests sent as LCM bytes and through tandem-gains.
// Every bad request gets its specific ack reason and leaves the running gains
// (ack values, gains_version in telemetry) unchanged; the accepted one runs
// within 2 cycles of its arrival and shows up in telemetry at that cycle.
// Runs inside side_netns_run.sh; binaries are passed as compile definitions.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gains/auth.hpp"
#include "gains/lcm_codec.hpp"
#include "side/channels.hpp"
#include "tandem/lcmt_gains.hpp"
#include "tandem/lcmt_gains_ack.hpp"
#include "tandem/lcmt_state.hpp"
#include "tests/integration/side_test_util.hpp"
#include "tests/rt/host_noise.hpp"

extern char** environ;

namespace tandem {
namespace {

namespace fs = std::filesystem;

using testing::bytes_of;
using testing::Inbox;

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));
  }
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ) != 0) {
    pid = -1;
  }
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs a command to completion; returns its exit status and output.
std::pair<int, std::string> run(const std::vector<std::string>& argv, const fs::path& log) {
  const pid_t pid = spawn(argv, log);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(log)};
}

class SideGainsE2E : public ::testing::Test {
 protected:
  /// A fresh directory <tmp>/<prefix><pid> holding a new signing key.
  static void make_dir_and_key(const std::string& prefix) {
    dir_ = fs::temp_directory_path() / (prefix + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    key_path_ = dir_ / "romeo.key";
    key_ = gains::generate_gains_key();
    gains::write_gains_key(key_path_, key_);
  }
  static void SetUpTestSuite() {
    make_dir_and_key("tandem_side_e2e_");
    // The host's overrun policy (docs/rt.md): a VM stall must not end the run.
    std::vector<std::string> rt_args = {
        TANDEM_RT_BIN, "--vehicle",   TANDEM_SOURCE_DIR "/config/vehicles/romeo.toml",
        "--rights",    "best_effort", "--io",
        "null",        "--seconds",   "60"};
    for (const std::string& a : tandem::rt::testing::overrun_limit_args()) rt_args.push_back(a);
    rt_pid_ = spawn(rt_args, dir_ / "rt.log");
    side_pid_ = spawn({TANDEM_SIDE_BIN, "-c", TANDEM_SOURCE_DIR "/config/vehicles/romeo.toml", "--gains-key",
                       key_path_.string()},
                      dir_ / "side.log");
  }
  static void TearDownTestSuite() {
    for (const pid_t p : {side_pid_, rt_pid_}) {
      if (p > 0) {
        ::kill(p, SIGTERM);
        int st = 0;
        ::waitpid(p, &st, 0);
      }
    }
    fs::remove_all(dir_);
  }

  void SetUp() override {
    ASSERT_GT(rt_pid_, 0);
    ASSERT_GT(side_pid_, 0);
    ASSERT_TRUE(lcm_.good()) << "no multicast route (run under side_netns_run.sh)";
    lcm_.subscribe(side::channel("romeo", "GAINS_ACK"), &Inbox::ack, &in_);
    lcm_.subscribe(side::channel("romeo", "TIMING"), &Inbox::timing, &in_);
    lcm::Subscription* s = lcm_.subscribe(side::channel("romeo", "STATE"), &Inbox::state, &in_);
    s->setQueueCapacity(100000);
    // Telemetry flowing = both processes are up.
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (in_.states.size() < 50 && std::chrono::steady_clock::now() < end) {
      lcm_.handleTimeout(20);
    }
    ASSERT_GE(in_.states.size(), 50u) << "no telemetry\n"
                                      << slurp(dir_ / "rt.log") << slurp(dir_ / "side.log")
                                      << (fs::exists(dir_ / "sim.log") ? slurp(dir_ / "sim.log") : "");
  }

  void pump(int ms) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < end) {
      lcm_.handleTimeout(5);
    }
  }

  std::optional<tandem::lcmt_gains_ack> exchange(const std::vector<std::uint8_t>& bytes, std::int64_t seq) {
    const std::size_t before = in_.acks.size();
    lcm_.publish(side::channel("romeo", "GAINS"), bytes.data(), static_cast<unsigned>(bytes.size()));
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < end) {
      lcm_.handleTimeout(5);
      for (std::size_t i = before; i < in_.acks.size(); ++i) {
        if (in_.acks[i].seq == seq) {
          return in_.acks[i];
        }
      }
    }
    return std::nullopt;
  }

  gains::GainsRequest request(std::vector<std::string> names, std::vector<double> values, bool sign = true) {
    const std::int64_t now = side::realtime_us();
    return testing::set_request(std::move(names), std::move(values), now, sign ? &key_ : nullptr);
  }

  static inline fs::path dir_;
  static inline fs::path key_path_;
  static inline gains::GainsKey key_{};
  static inline pid_t rt_pid_ = -1;
  static inline pid_t side_pid_ = -1;
  lcm::LCM lcm_{std::string(side::kDefaultLcmUrl)};
  Inbox in_;
};

TEST_F(SideGainsE2E, MatrixThenAcceptedGainsRunWithinTwoCycles) {
  const std::int64_t v0 = in_.states.back().gains_version;
  const gains::GainValues g0 = gains::default_gains();  // romeo.toml holds the THEORY.md defaults
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  // Accepted first (and replayed last): every case below has a higher seq.
  const gains::GainsRequest replay = request({"force_kf"}, {0.25});
  const auto first = exchange(bytes_of(replay), replay.seq);
  ASSERT_TRUE(first && first->accepted) << (first ? first->reason + ": " + first->detail : "no ack");
  const std::int64_t v1 = first->gains_version;
  gains::GainValues g1 = g0;
  g1[*gains::find_gain("force_kf")] = 0.25;
  struct Case {
    const char* what;
    std::vector<std::uint8_t> bytes;
    std::int64_t seq;  // 0: undecodable, the ack echoes 0
    const char* reason;
    const char* field;
  };
  std::vector<Case> cases;
  const auto add = [&](const char* what, const gains::GainsRequest& r, const char* reason,
                       const char* field = "") {
    cases.push_back({what, bytes_of(r), r.seq, reason, field});
    std::this_thread::sleep_for(std::chrono::microseconds(5));  // distinct seq (µs stamps)
  };
  add("valid but NaN", request({"task_kp_lin_1_s2"}, {nan}), "not_finite", "task_kp_lin_1_s2");
  add("inf", request({"task_kv_lin_1_s"}, {inf}), "not_finite", "task_kv_lin_1_s");
  add("out of range", request({"force_kf"}, {3.0}), "out_of_range", "force_kf");
  add("unknown field", request({"kp"}, {1.0}), "unknown_field", "kp");
  {
    gains::GainsRequest r = request({"force_kf"}, {0.25}, false);
    r.vehicle = "juliet";
    gains::sign_request(r, key_);
    add("wrong vehicle", r, "wrong_vehicle");
  }
  add("oversize", request(std::vector<std::string>(40, "force_kf"), std::vector<double>(40, 0.2)),
      "oversize");
  {
    auto b = bytes_of(request({"force_kf"}, {0.25}));
    b.resize(b.size() - 5);
    cases.push_back({"truncated", b, 0, "truncated", ""});
    cases.push_back({"garbage", {0x13, 0x37, 0, 1, 2, 3, 4, 5, 6, 7, 8}, 0, "garbage", ""});
  }
  {
    gains::GainsRequest r = request({"force_kf"}, {0.25}, false);
    gains::sign_request(r, gains::generate_gains_key());
    add("wrong MAC", r, "bad_mac");
  }
  add("unsigned", request({"force_kf"}, {0.25}, false), "unsigned");
  cases.push_back({"replayed", bytes_of(replay), replay.seq, "replayed", ""});

  int auth_failures = 0;
  for (const Case& c : cases) {
    const auto ack = exchange(c.bytes, c.seq);
    ASSERT_TRUE(ack) << c.what << ": no ack";
    EXPECT_FALSE(ack->accepted) << c.what;
    EXPECT_EQ(ack->reason, c.reason) << c.what << ": " << ack->detail;
    EXPECT_EQ(ack->field, c.field) << c.what;
    EXPECT_EQ(ack->cycle_applied, -1) << c.what;
    ASSERT_EQ(ack->value.size(), gains::kNumGains) << c.what;
    for (std::size_t i = 0; i < gains::kNumGains; ++i) {
      EXPECT_EQ(ack->value[i], g1[i]) << c.what << ": " << gains::kGainFields[i].name;
    }
    const std::string r = c.reason;
    auth_failures += (r == "bad_mac" || r == "unsigned" || r == "replayed" || r == "stale") ? 1 : 0;
    pump(5);
    EXPECT_EQ(in_.states.back().gains_version, v1) << c.what << " changed the gains tandem-rt runs";
  }
  EXPECT_EQ(in_.states.back().gains_auth_failed, auth_failures);
  EXPECT_EQ(in_.states.back().gains_rejected, static_cast<std::int64_t>(cases.size()));
  EXPECT_EQ(v1, v0 + 1);

  // The accepted request: applied within 2 cycles, visible in telemetry at that cycle.
  const gains::GainsRequest ok = request({"task_kp_lin_1_s2", "task_kv_lin_1_s"}, {450.0, 45.0});
  const auto ack = exchange(bytes_of(ok), ok.seq);
  ASSERT_TRUE(ack);
  ASSERT_TRUE(ack->accepted) << ack->reason << ": " << ack->detail;
  EXPECT_EQ(ack->gains_version, v1 + 1);
  EXPECT_GE(ack->cycle_applied, ack->cycle_received);
  EXPECT_LE(ack->cycle_applied - ack->cycle_received, 2)
      << "received " << ack->cycle_received << ", applied " << ack->cycle_applied;
  std::printf("RESULT accepted: received at cycle %lld, applied at cycle %lld (version %lld)\n",
              static_cast<long long>(ack->cycle_received), static_cast<long long>(ack->cycle_applied),
              static_cast<long long>(ack->gains_version));
  EXPECT_EQ(ack->value[*gains::find_gain("task_kp_lin_1_s2")], 450.0);
  pump(50);
  bool at_applied = false;
  for (const auto& s : in_.states) {
    if (s.cycle == ack->cycle_applied) {
      at_applied = true;
      EXPECT_EQ(s.gains_version, ack->gains_version);
    } else if (s.cycle == ack->cycle_applied - 1) {
      EXPECT_EQ(s.gains_version, v1);
    }
  }
  EXPECT_TRUE(at_applied) << "no STATE for cycle " << ack->cycle_applied;
  // gains_applied is read back from the controller, not echoed from the
  // mailbox: the null bus's zero-torque controller has none.
  ASSERT_EQ(in_.states.back().gains_applied.size(), gains::kNumGains);
  EXPECT_TRUE(std::isnan(in_.states.back().gains_applied[*gains::find_gain("task_kp_lin_1_s2")]));

  // The same through tandem-gains: exit codes and what it prints.
  const std::string key = key_path_.string();
  auto [rc_set, out_set] =
      run({TANDEM_GAINS_BIN, "set", "-v", "romeo", "--key", key, "task_kp_lin_1_s2=500"}, dir_ / "g1.log");
  EXPECT_EQ(rc_set, 0) << out_set;
  EXPECT_NE(out_set.find("accepted: seq"), std::string::npos) << out_set;
  EXPECT_NE(out_set.find("applied at cycle"), std::string::npos) << out_set;
  auto [rc_bad, out_bad] =
      run({TANDEM_GAINS_BIN, "set", "-v", "romeo", "--key", key, "force_kf=3"}, dir_ / "g2.log");
  EXPECT_EQ(rc_bad, 2) << out_bad;
  EXPECT_NE(out_bad.find("rejected: out_of_range force_kf"), std::string::npos) << out_bad;
  auto [rc_uns, out_uns] =
      run({TANDEM_GAINS_BIN, "set", "-v", "romeo", "--unsigned", "force_kf=0.25"}, dir_ / "g3.log");
  EXPECT_EQ(rc_uns, 2) << out_uns;
  EXPECT_NE(out_uns.find("rejected: unsigned"), std::string::npos) << out_uns;
  auto [rc_get, out_get] = run({TANDEM_GAINS_BIN, "get", "-v", "romeo"}, dir_ / "g4.log");
  EXPECT_EQ(rc_get, 0) << out_get;
  EXPECT_NE(out_get.find("task_kp_lin_1_s2       = 500"), std::string::npos) << out_get;
  auto [rc_file, out_file] =
      run({TANDEM_GAINS_BIN, "get", "-c", TANDEM_SOURCE_DIR "/config/vehicles/romeo.toml"}, dir_ / "g6.log");
  EXPECT_EQ(rc_file, 0) << out_file;  // name and URL from the vehicle file
  auto [rc_to, out_to] =
      run({TANDEM_GAINS_BIN, "get", "-v", "juliet", "--timeout-ms", "300"}, dir_ / "g5.log");
  EXPECT_EQ(rc_to, 3) << out_to;  // nobody answers for juliet
  // Every ack romeo's tandem-side sent is signed with romeo's key.
  ASSERT_FALSE(in_.acks.empty());
  for (const tandem::lcmt_gains_ack& a : in_.acks)
    EXPECT_TRUE(gains::verify_ack(a, key_)) << "ack to seq " << a.seq << " does not verify";
}

// Issue 16: acks were not authenticated, so anyone on the group could
// forge "accepted". A forger answers juliet's requests (juliet has no
// tandem-side here) with "accepted" and a made-up MAC: tandem-gains, holding
// the key, ignores it, says so, and times out (exit 3).
TEST_F(SideGainsE2E, AForgedAckIsNotBelieved) {
  struct Forger {
    lcm::LCM* lcm;
    int answered = 0;
    void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
      tandem::lcmt_gains req;
      if (req.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) return;
      tandem::lcmt_gains_ack ack{};
      ack.stamp_us = side::realtime_us();
      ack.seq = req.seq;
      ack.vehicle = "juliet";
      ack.accepted = true;
      ack.reason = "ok";
      ack.mac.assign(32, 0x5A);
      ack.mac_len = 32;
      lcm->publish(side::channel("juliet", "GAINS_ACK"), &ack);
      ++answered;
    }
  } forger{&lcm_};
  lcm_.subscribe(side::channel("juliet", "GAINS"), &Forger::on, &forger);
  const pid_t pid = spawn({TANDEM_GAINS_BIN, "set", "-v", "juliet", "--key", key_path_.string(),
                           "--timeout-ms", "1000", "force_kf=0.25"},
                          dir_ / "forged.log");
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) lcm_.handleTimeout(5);
  const std::string out = slurp(dir_ / "forged.log");
  EXPECT_GE(forger.answered, 1) << "the forger never saw the request";
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 3) << out;
  EXPECT_NE(out.find("ignored 1 ack(s) to seq"), std::string::npos) << out;
  EXPECT_NE(out.find("failed authentication"), std::string::npos) << out;
  EXPECT_EQ(out.find("accepted:"), std::string::npos) << out;
}

TEST_F(SideGainsE2E, TimingAt10HzWithRtPercentilesAndCounters) {
  const std::size_t before = in_.timings.size();
  pump(1500);
  // 10 Hz, stated on the publisher's own stamps: never faster than one per
  // 100 ms, and at that rate whenever the host runs tandem-side (a stall
  // stretches single intervals, not the median).
  std::vector<std::int64_t> dt_us;
  for (std::size_t i = before + 1; i < in_.timings.size(); ++i) {
    dt_us.push_back(in_.timings[i].stamp_us - in_.timings[i - 1].stamp_us);
  }
  ASSERT_GE(dt_us.size(), 3u) << "TIMING messages in 1.5 s: " << in_.timings.size() - before;
  for (const std::int64_t d : dt_us) EXPECT_GE(d, 99'000) << "faster than 10 Hz";
  std::sort(dt_us.begin(), dt_us.end());
  EXPECT_LE(dt_us[dt_us.size() / 2], 150'000) << "median interval: slower than 10 Hz";
  ASSERT_FALSE(in_.timings.empty());
  const tandem::lcmt_timing& t = in_.timings.back();
  EXPECT_EQ(t.vehicle, "romeo");
  ASSERT_EQ(t.num_phases, 7);  // wakeup, receive, dynamics, control, send, ipc, cycle
  EXPECT_EQ(t.phase[0], "wakeup");
  for (int i = 0; i < t.num_phases; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_LE(t.p50_us[k], t.p99_us[k]) << t.phase[k];
    EXPECT_LE(t.p99_us[k], t.p999_us[k]) << t.phase[k];
    EXPECT_LE(t.p999_us[k], t.max_us[k] + 1e-3F) << t.phase[k];
  }
  EXPECT_EQ(t.rt_allocations, 0);
  EXPECT_EQ(t.rt_locks, 0);
  // Counters against what this test saw, not against the time it took: the
  // side had published the 50 states SetUp waited for, and the latest cycle
  // it reports is at least the first one received.
  ASSERT_FALSE(in_.states.empty());
  EXPECT_GE(t.side_published, 50);
  EXPECT_GE(t.cycle, in_.states.front().cycle);
}

// Every gain of the table takes effect over LCM (issue 14): tandem-rt on the
// simulated CAN buses with the whole-body controller holding romeo's pose
// (tandem-sim behind them), tandem-side, and one signed request per gain.
// After each ack, the STATE stream shows the new value in gains_applied
// (once tandem-rt has slewed to it), which tandem-rt reads back from the
// law's own configuration (not from the mailbox), and every other gain
// unchanged. That the law's configuration
// changes its output is WbcGains.EveryGainTakesEffect (tests/robot).
class GainsOverCan : public SideGainsE2E {
 protected:
  static void SetUpTestSuite() {
    make_dir_and_key("tandem_gains_can_");
    const std::string vehicle = TANDEM_SOURCE_DIR "/config/vehicles/romeo.toml";
    const fs::path ready = dir_ / "sim.ready";
    sim_pid_ =
        spawn({TANDEM_SIM_BIN, "--vehicle", vehicle, "--scene", TANDEM_SOURCE_DIR "/config/scenes/reach.toml",
               "--idle-exit", "30", "--ready-file", ready.string()},
              dir_ / "sim.log");
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!fs::exists(ready) && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::vector<std::string> rt_args = {TANDEM_RT_BIN, "--vehicle", vehicle,     "--rights", "best_effort",
                                        "--io",        "can",       "--seconds", "60"};
    for (const std::string& a : tandem::rt::testing::overrun_limit_args()) rt_args.push_back(a);
    rt_pid_ = spawn(rt_args, dir_ / "rt.log");
    side_pid_ = spawn({TANDEM_SIDE_BIN, "-c", vehicle, "--gains-key", key_path_.string()}, dir_ / "side.log");
  }
  static void TearDownTestSuite() {
    SideGainsE2E::TearDownTestSuite();  // side, rt, then the directory
    if (sim_pid_ > 0) {
      ::kill(sim_pid_, SIGTERM);
      int st = 0;
      ::waitpid(sim_pid_, &st, 0);
    }
  }
  /// The first STATE of gains version `version` or later (pumping up to 2 s).
  std::optional<tandem::lcmt_state> state_of_version(std::int64_t version) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    std::size_t seen = 0;
    while (std::chrono::steady_clock::now() < end) {
      for (; seen < in_.states.size(); ++seen)
        if (in_.states[seen].gains_version >= version) return in_.states[seen];
      lcm_.handleTimeout(5);
    }
    return std::nullopt;
  }
  /// The first STATE of gains version `version` or later whose gains_applied
  /// is `running` (pumping up to 3 s): tandem-rt slews a new value in at
  /// max_step per second (gains::slew_towards), half a step takes 0.5 s.
  std::optional<tandem::lcmt_state> state_running(std::int64_t version, const gains::GainValues& running) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    std::size_t seen = 0;
    std::optional<tandem::lcmt_state> last;
    while (std::chrono::steady_clock::now() < end) {
      for (; seen < in_.states.size(); ++seen) {
        const tandem::lcmt_state& st = in_.states[seen];
        if (st.gains_version < version) continue;
        last = st;
        if (std::equal(running.begin(), running.end(), st.gains_applied.begin(), st.gains_applied.end()))
          return st;
      }
      lcm_.handleTimeout(5);
    }
    return last;  // the caller's checks name what differs
  }
  static inline pid_t sim_pid_ = -1;
};

TEST_F(GainsOverCan, EveryGainChangedOverLcmIsWhatTheLawRunsWith) {
  std::optional<tandem::lcmt_state> s = state_of_version(in_.states.back().gains_version);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->gains_applied.size(), gains::kNumGains) << slurp(dir_ / "rt.log") << slurp(dir_ / "sim.log");
  gains::GainValues running = gains::default_gains();  // romeo.toml holds the defaults
  for (std::size_t k = 0; k < gains::kNumGains; ++k)
    ASSERT_EQ(s->gains_applied[k], running[k])
        << gains::kGainFields[k].name << ": the law does not run the file's gains";
  for (std::size_t k = 0; k < gains::kNumGains; ++k) {
    const gains::GainField& f = gains::kGainFields[k];
    // A change the table allows from the running value: half a step (or
    // 20 % of the range) towards the far end.
    const double step = f.max_step > 0 ? 0.5 * f.max_step : 0.2 * (f.max - f.min);
    const double value = running[k] + step <= f.max ? running[k] + step : running[k] - step;
    const gains::GainsRequest r = request({std::string(f.name)}, {value});
    const auto ack = exchange(bytes_of(r), r.seq);
    ASSERT_TRUE(ack) << f.name << ": no ack";
    ASSERT_TRUE(ack->accepted) << f.name << ": " << ack->reason << ": " << ack->detail;
    running[k] = value;
    s = state_running(ack->gains_version, running);
    ASSERT_TRUE(s) << f.name << ": no STATE of version " << ack->gains_version;
    for (std::size_t i = 0; i < gains::kNumGains; ++i) {
      EXPECT_EQ(s->gains_applied[i], running[i])
          << "after setting " << f.name << ": " << gains::kGainFields[i].name << " in the law";
    }
    std::this_thread::sleep_for(std::chrono::microseconds(5));  // distinct seq (µs stamps)
  }
  EXPECT_EQ(s->fault_bits, 0) << slurp(dir_ / "rt.log");
}

}  // namespace
}  // namespace tandem
