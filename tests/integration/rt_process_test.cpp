// tandem-rt as a process: --check-rt over 10 s, missing rights under both
// policies, SIGTERM through the safe state, a second instance, a stale
// region, a bad vehicle file. Each case checks its message and exit code.
#include <fcntl.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/tandem-rt/exit_codes.hpp"
#include "ipc/shm_layout.hpp"
#include "robot/control_loop.hpp"
#include "tests/apps/vehicle_test_util.hpp"
#include "tests/rt/drop_rights.hpp"
#include "tests/rt/host_noise.hpp"

namespace tandem {
namespace {

namespace ex = apps::rt_exit;

/// A vehicle file with a name of its own (shm names are per vehicle).
struct TestVehicle {
  explicit TestVehicle(const std::string& tag) {
    name = "rtproc_" + tag + "_" + std::to_string(::getpid());
    std::string text = testing::flat_vehicle_text("romeo");
    const std::string from = "name = \"romeo\"";
    text.replace(text.find(from), from.size(), "name = \"" + name + "\"");
    path = dir.write(name + ".toml", text);
  }
  testing::VehicleDir dir;
  std::string name;
  std::string path;
};

/// `--overrun-limit N` of the host's policy, asked of scripts/host-check once.
const std::vector<std::string>& overrun_args() {
  static const std::vector<std::string> a = rt::testing::overrun_limit_args();
  return a;
}

struct Result {
  int code = -1;
  std::string out, err;
};

class Proc {
 public:
  Proc(const std::vector<std::string>& args, bool drop_rights) {
    (void)overrun_args();  // popen before fork, not in the child
    char out_t[] = "/tmp/tandem-rtproc-out-XXXXXX";
    char err_t[] = "/tmp/tandem-rtproc-err-XXXXXX";
    const int out_fd = ::mkstemp(out_t);
    const int err_fd = ::mkstemp(err_t);
    out_path_ = out_t;
    err_path_ = err_t;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out_fd, 1);
      ::dup2(err_fd, 2);
      if (drop_rights && tandem::rt::testing::drop_rt_rights() != 0) ::_exit(90);
      std::vector<char*> argv;
      std::string bin = TANDEM_RT_BIN;
      argv.push_back(bin.data());
      // The executive alone: no drives, zero torque (the CAN path is tests/integration/scenario_*).
      // The host's overrun policy (docs/rt.md): machine noise must not end these runs.
      std::vector<std::string> copy = {"--io", "null"};
      for (auto& a : overrun_args()) copy.push_back(a);
      copy.insert(copy.end(), args.begin(), args.end());
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(bin.c_str(), argv.data());
      ::_exit(91);
    }
    ::close(out_fd);
    ::close(err_fd);
  }
  ~Proc() {
    if (pid_ > 0 && code_ < 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    ::unlink(out_path_.c_str());
    ::unlink(err_path_.c_str());
  }
  Proc(const Proc&) = delete;
  Proc& operator=(const Proc&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  Result wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return {code_, testing::read_text(out_path_), testing::read_text(err_path_)};
  }

 private:
  pid_t pid_ = -1;
  int code_ = -1;
  std::string out_path_, err_path_;
};

Result run(const std::vector<std::string>& args, bool drop_rights = false) {
  Proc p(args, drop_rights);
  return p.wait();
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

/// True if a tandem-rt's telemetry region of `vehicle` can be attached now.
bool attach_telemetry_once(const std::string& vehicle) {
  try {
    (void)rt::ShmRegion::attach(shm::telemetry_shm_name(vehicle), shm::kTelemetryLayout);
    return true;
  } catch (const rt::ShmError&) {
    return false;
  }
}

/// Attaches to a running tandem-rt's telemetry (retrying while it starts).
std::optional<rt::ShmRegion> attach_telemetry(const std::string& vehicle) {
  for (int i = 0; i < 200; ++i) {
    try {
      return rt::ShmRegion::attach(shm::telemetry_shm_name(vehicle), shm::kTelemetryLayout);
    } catch (const rt::ShmError&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return std::nullopt;
}

TEST(TandemRt, CheckRtTenSecondsCountsZero) {
  const TestVehicle v("check");
  const std::string timing_json = v.dir.write("timing.json", "");
  const Result r =
      run({"--check-rt", "--vehicle", v.path, "--rights", "best_effort", "--timing-json", timing_json});
  EXPECT_EQ(r.code, ex::kOk) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "check-rt: OK: 0 allocations, 0 locks in the RT section after start")) << r.out;
  EXPECT_TRUE(contains(r.out, "check-rt: OK: 0 system calls in the RT section besides clock_nanosleep"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "RT section after start: 0 allocations, 0 frees, 0 locks")) << r.out;
  // Stated against what tandem-rt's loop reports, not against the wall
  // clock: every grid period since the loop started either ran a cycle or
  // was counted as skipped (a VM stall skips periods, never hides them), and
  // the grid advanced at the vehicle's 1 ms period over the run time.
  const nlohmann::json j = nlohmann::json::parse(testing::read_text(timing_json));
  const double cycles = j.at("cycles").get<double>();
  const double skipped = j.at("skipped_periods").get<double>();
  const double grid = j.at("grid_periods").get<double>();
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.out, m, std::regex("tandem-rt " + v.name + ": [0-9]+ cycles in ([0-9.]+) s")))
      << r.out;
  const double seconds = std::stod(m[1].str());
  EXPECT_GE(seconds, 9.9) << "--check-rt runs 10 s by default";
  EXPECT_EQ(cycles, grid - skipped) << "one cycle per grid period not skipped\n" << r.out;
  // The run time is printed to 0.1 s and includes the start and the safe stop.
  EXPECT_LE(grid, seconds * 1000.0 + 50) << r.out;
  EXPECT_GE(grid, seconds * 1000.0 - 500) << r.out;
  // The real-time part: the loop ran most of its periods. Where more than
  // half were skipped, that is the host only if it is a shared host
  // (scripts/host-check) and the cycle's own work fits the period at p99;
  // a controller too slow for its period still fails here.
  double work_p99_us = 0;
  for (const char* ph : {"receive", "dynamics", "control", "send", "ipc"}) {
    work_p99_us += j.at("phases").at(ph).at("p99_us").get<double>();
  }
  if (skipped > 0.5 * grid && rt::testing::host_overrun_limit().has_value() && work_p99_us < 1000.0) {
    rt::testing::report_host_too_noisy(
        std::to_string(static_cast<long>(skipped)) + " of " + std::to_string(static_cast<long>(grid)) +
        " periods skipped during --check-rt on a shared host, the cycle's work "
        "p99 " +
        std::to_string(work_p99_us) + " us");
  } else {
    EXPECT_GE(cycles, 0.5 * grid) << r.out;
  }
  EXPECT_TRUE(contains(r.out, "wakeup ")) << "per-phase summary printed";
}

TEST(TandemRt, EnforceWithoutRightsExits4NamingWhatIsMissing) {
  const TestVehicle v("enforce");
  const Result r = run({"--vehicle", v.path, "--seconds", "1"}, /*drop_rights=*/true);
  EXPECT_EQ(r.code, ex::kRights) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "tandem-rt: real-time rights missing (rights policy: enforce):")) << r.err;
  EXPECT_TRUE(contains(r.err, "SCHED_FIFO priority 80: Operation not permitted")) << r.err;
  EXPECT_TRUE(contains(r.err, "refusing to run vehicle " + v.name)) << r.err;
}

TEST(TandemRt, BestEffortWithoutRightsWarnsAndRuns) {
  const TestVehicle v("besteffort");
  const Result r = run({"--vehicle", v.path, "--seconds", "1", "--rights", "best_effort"}, true);
  EXPECT_EQ(r.code, ex::kOk) << r.out << r.err;
  EXPECT_TRUE(contains(r.err, "WARNING: running WITHOUT full real-time rights (rights policy: best_effort)"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "WARNING:   missing SCHED_FIFO priority 80")) << r.err;
  EXPECT_TRUE(contains(r.out, "SCHED_OTHER on core 1")) << "reports what it actually got\n" << r.out;
}

// Every terminating signal a shell, a terminal or systemd sends is a safe
// stop, not the default action (SIGHUP and SIGQUIT left the drives enabled:
// issue 16).
void signal_drives_to_the_safe_state(int sig, const std::string& tag) {
  const TestVehicle v(tag);
  Proc p({"--vehicle", v.path, "--rights", "best_effort"}, false);
  auto region = attach_telemetry(v.name);
  ASSERT_TRUE(region.has_value()) << "tandem-rt did not create its telemetry region";
  auto* t = region->as<shm::TelemetryRegion>();
  while (t->status.cycles.load() < 100) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::vector<shm::TelemetrySample> s;
  shm::TelemetrySample x;
  while (t->ring.pop(x)) s.clear();  // keep only what comes after the signal
  ::kill(p.pid(), sig);
  const Result r = p.wait();
  while (t->ring.pop(x)) s.push_back(x);  // our mapping outlives the unlinked region
  EXPECT_EQ(r.code, ex::kOk) << r.err;
  EXPECT_TRUE(contains(r.out, std::string(::strsignal(sig)) + ": driving to the safe state")) << r.out;
  EXPECT_TRUE(contains(r.out, "phase        p50 us")) << r.out;
  ASSERT_GE(s.size(), static_cast<std::size_t>(robot::ControlLoop::kSafeCycles));
  for (std::size_t i = s.size() - robot::ControlLoop::kSafeCycles; i < s.size(); ++i) {
    EXPECT_NE(s[i].fault_bits & shm::kFaultSafeStop, 0u);
  }
  EXPECT_EQ(t->status.running.load(), 0u);
}

TEST(TandemRt, SigtermDrivesToTheSafeStateThenExits) {
  signal_drives_to_the_safe_state(SIGTERM, "sigterm");
}
TEST(TandemRt, SighupDrivesToTheSafeStateThenExits) {
  signal_drives_to_the_safe_state(SIGHUP, "sighup");
}
TEST(TandemRt, SigquitDrivesToTheSafeStateThenExits) {
  signal_drives_to_the_safe_state(SIGQUIT, "sigquit");
}

TEST(TandemRt, SecondInstanceOfAVehicleExits5) {
  const TestVehicle v("twice");
  Proc first({"--vehicle", v.path, "--rights", "best_effort", "--seconds", "5"}, false);
  ASSERT_TRUE(attach_telemetry(v.name).has_value());
  const Result r = run({"--vehicle", v.path, "--rights", "best_effort", "--seconds", "1"});
  EXPECT_EQ(r.code, ex::kShm) << r.err;
  EXPECT_TRUE(contains(r.err, "vehicle " + v.name + " is already run by pid " + std::to_string(first.pid())))
      << r.err;
  ::kill(first.pid(), SIGINT);
  EXPECT_EQ(first.wait().code, ex::kOk);
}

// Removing the first instance's regions must not let a second one start
// beside it (it then deleted the first's regions when it exited: issue 16):
// the per-vehicle lock is not in /dev/shm, and the kernel releases it however
// the owner ends.
TEST(TandemRt, ASecondInstanceIsRefusedWithTheFirstsRegionsRemoved) {
  const TestVehicle v("twice_rm");
  Proc first({"--vehicle", v.path, "--rights", "best_effort", "--seconds", "5"}, false);
  ASSERT_TRUE(attach_telemetry(v.name).has_value());
  for (const char* r : {"telemetry", "gains"}) {
    const std::string shm = "/dev/shm/tandem-" + v.name + "-" + r;
    ASSERT_EQ(::unlink(shm.c_str()), 0) << shm;
  }
  const Result r = run({"--vehicle", v.path, "--rights", "best_effort", "--seconds", "1"});
  EXPECT_EQ(r.code, ex::kShm) << r.err;
  EXPECT_TRUE(contains(r.err, "vehicle " + v.name + " is already run by pid " + std::to_string(first.pid())))
      << r.err;
  ::kill(first.pid(), SIGKILL);  // the lock goes with the process, whatever ends it
  (void)first.wait();
  const Result again = run({"--vehicle", v.path, "--rights", "best_effort", "--seconds", "0.3"});
  EXPECT_EQ(again.code, ex::kOk) << again.err;
}

// Issue 16 (the shm removed): unlinking a running controller's regions
// changes nothing for it: it keeps its mappings, runs to its end through the
// safe stop and exits 0; only a new tandem-side cannot attach until it
// restarts (docs/safety.md).
TEST(TandemRt, RemovingTheRegionsOfARunningControllerChangesNothingForIt) {
  const TestVehicle v("rm_running");
  Proc first({"--vehicle", v.path, "--rights", "best_effort", "--seconds", "1.5"}, false);
  ASSERT_TRUE(attach_telemetry(v.name).has_value());
  for (const char* r : {"telemetry", "gains"}) {
    const std::string shm = "/dev/shm/tandem-" + v.name + "-" + r;
    ASSERT_EQ(::unlink(shm.c_str()), 0) << shm;
  }
  const Result r = first.wait();
  EXPECT_EQ(r.code, ex::kOk) << r.err;
  EXPECT_TRUE(contains(r.out + r.err, "safe state reached")) << r.out << r.err;
  EXPECT_FALSE(attach_telemetry_once(v.name)) << "nothing left to attach to";
}

TEST(TandemRt, StaleRegionOfADeadInstanceIsReplaced) {
  const TestVehicle v("stale");
  Proc first({"--vehicle", v.path, "--rights", "best_effort"}, false);
  ASSERT_TRUE(attach_telemetry(v.name).has_value());
  ::kill(first.pid(), SIGKILL);  // dies without unlinking its regions
  (void)first.wait();
  const Result r = run({"--vehicle", v.path, "--rights", "best_effort", "--seconds", "0.5"});
  EXPECT_EQ(r.code, ex::kOk) << r.err;
  EXPECT_TRUE(contains(r.err, "tandem-rt: /tandem-" + v.name +
                                  "-telemetry: replaced a stale region of dead writer pid " +
                                  std::to_string(first.pid())))
      << r.err;
}

TEST(TandemRt, BadVehicleFileExits3WithEveryProblem) {
  testing::VehicleDir dir;
  std::string text = testing::flat_vehicle_text("romeo");
  text.replace(text.find("priority = 80"), 13, "priority = 800");
  text.replace(text.find("period_us = 1000"), 16, "period_us = 1000\nperiod_ms = 1");
  const std::string path = dir.write("bad.toml", text);
  const Result r = run({"--vehicle", path});
  EXPECT_EQ(r.code, ex::kConfig);
  EXPECT_TRUE(contains(r.err, path + ":9: rt.priority: out of range: 800 (allowed: 1..99)")) << r.err;
  EXPECT_TRUE(contains(r.err, path + ":11: rt.period_ms: unknown key")) << r.err;
}

// DESIGN.md "CAN bus budget": the CAN FD arm buses slowed to a 1 Mbit/s
// data phase no longer fit; tandem-rt refuses before anything starts and
// prints the per-bus, per-node table.
TEST(TandemRt, OverloadedBusLayoutIsRefusedWithTheTable) {
  testing::VehicleDir dir;
  std::string text = testing::flat_vehicle_text("romeo");
  for (auto pos = text.find("data_bitrate = 5000000"); pos != std::string::npos;
       pos = text.find("data_bitrate = 5000000")) {
    text.replace(pos, 22, "data_bitrate = 1000000");
  }
  const std::string path = dir.write("overloaded.toml", text);
  const Result r = run({"--vehicle", path, "--seconds", "1", "--rights", "best_effort"});
  EXPECT_EQ(r.code, ex::kConfig);
  EXPECT_TRUE(contains(r.err, path + ": buses: worst-case bus load above the limit, refusing to start"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "bus arm_b: cycle 1000 us")) << r.err;
  EXPECT_TRUE(contains(r.err, "OVERLOADED")) << r.err;
  EXPECT_FALSE(contains(r.out, "RT section after start")) << "the loop must not have run";
}

}  // namespace
}  // namespace tandem
