#include "host/cyclictest.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "error/error.hpp"

extern char** environ;

namespace tandem::host {
namespace {

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string last_line(const std::string& text) {
  std::string line, last;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last.empty() ? "no output" : last;
}

struct Spawned {
  int status = -1;  ///< exit status, -1 if it could not run or was killed
  std::string stderr_text;
};

// Runs argv with stdout and stderr into files of `dir`; kills it after `timeout_s`.
Spawned spawn_and_wait(const std::vector<std::string>& argv, const std::filesystem::path& dir,
                       int timeout_s) {
  Spawned out;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string err_path = (dir / "stderr.txt").string();
  const std::string out_path = (dir / "stdout.txt").string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    out.stderr_text = std::string("cannot run ") + argv[0] + ": " + std::strerror(rc);
    return out;
  }
  // cyclictest ends itself after -D; the deadline only guards against a hang.
  const std::int64_t polls = static_cast<std::int64_t>(timeout_s) * 20;
  int status = 0;
  bool done = false;
  for (std::int64_t i = 0; i < polls && !done; ++i) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      done = true;
    } else {
      const timespec t{0, 50'000'000};
      nanosleep(&t, nullptr);
    }
  }
  if (!done) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    out.stderr_text = "cyclictest did not end within " + std::to_string(timeout_s) + " s (killed)";
    return out;
  }
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  out.stderr_text = read_file(err_path);
  return out;
}

}  // namespace

CyclictestResult parse_cyclictest_json(std::string_view json, std::int64_t period_us, double seconds) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::kIo, std::string("cyclictest output: not JSON: ") + e.what());
  }
  if (!doc.contains("thread") || !doc["thread"].contains("0")) {
    throw Error(ErrorKind::kIo, "cyclictest output: no \"thread\" \"0\" (was it run with -t 1 and --json?)");
  }
  const nlohmann::json& t = doc["thread"]["0"];
  if (!t.contains("max") || !t.contains("histogram") || !t["histogram"].is_object()) {
    throw Error(ErrorKind::kIo, "cyclictest output: thread 0 has no \"max\" or \"histogram\" (run with -h)");
  }
  CyclictestResult r;
  r.ran = true;
  r.period_us = period_us;
  r.seconds = seconds;
  // A captured file says how it was run: its -D (when `seconds` is 0) and -p.
  const std::string cmdline = doc.value("cmdline:", std::string());
  r.fifo = cmdline.find(" -p") != std::string::npos;
  if (r.seconds <= 0) {
    const std::size_t d = cmdline.find(" -D ");
    if (d != std::string::npos) r.seconds = std::atof(cmdline.c_str() + d + 4);
  }
  r.core = t.value("cpu", -1);
  std::map<std::int64_t, std::uint64_t> hist;
  std::uint64_t in_hist = 0;
  try {
    for (const auto& [key, count] : t["histogram"].items()) {
      const std::uint64_t n = count.get<std::uint64_t>();
      hist[std::stoll(key)] += n;
      in_hist += n;
    }
    r.max_us = t["max"].get<std::int64_t>();
    r.min_us = t.value("min", std::int64_t{0});
    r.wakeups = t.value("cycles", in_hist);
    r.kernel_realtime = doc.contains("sysinfo") && doc["sysinfo"].value("realtime", 0) != 0;
  } catch (const std::exception& e) {
    throw Error(ErrorKind::kIo, std::string("cyclictest output: bad histogram or counters: ") + e.what());
  }
  r.overflows = r.wakeups > in_hist ? r.wakeups - in_hist : 0;
  r.expected_wakeups =
      period_us > 0
          ? static_cast<std::uint64_t>(std::llround(r.seconds * 1e6 / static_cast<double>(period_us)))
          : 0;
  r.lost_wakeups = r.expected_wakeups > r.wakeups ? r.expected_wakeups - r.wakeups : 0;
  const std::uint64_t total = std::max(r.wakeups, in_hist);
  const auto percentile = [&](double q) {
    const double need = q * static_cast<double>(total);
    std::uint64_t seen = 0;
    for (const auto& [us, n] : hist) {
      seen += n;
      if (static_cast<double>(seen) >= need) return us;
    }
    return r.max_us;  // the quantile lies among the overflows
  };
  r.p50_us = percentile(0.50);
  r.p99_us = percentile(0.99);
  r.p999_us = percentile(0.999);
  return r;
}

CyclictestResult run_cyclictest(int core, std::int64_t period_us, int seconds) {
  CyclictestResult r;
  r.core = core;
  r.period_us = period_us;
  r.seconds = seconds;
  char tmpl[] = "/tmp/tandem-host-check-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    r.error = std::string("cannot create a temporary directory: ") + std::strerror(errno);
    return r;
  }
  const std::filesystem::path dir = tmpl;
  const std::string json_path = (dir / "cyclictest.json").string();
  const auto attempt = [&](bool fifo) {
    std::vector<std::string> argv = {"cyclictest", "-q"};
    if (fifo) argv.insert(argv.end(), {"-m", "-p", "90"});
    argv.insert(argv.end(), {"-t", "1", "-a", std::to_string(core), "-i", std::to_string(period_us), "-D",
                             std::to_string(seconds) + "s", "-h", "20000", "--json=" + json_path});
    std::filesystem::remove(json_path);
    return spawn_and_wait(argv, dir, seconds + 30);
  };
  Spawned s = attempt(true);
  std::string sched = "SCHED_FIFO 90, memory locked";
  bool fifo = true;
  if (s.status != 0 || !std::filesystem::exists(json_path)) {
    const std::string fifo_error = last_line(s.stderr_text);
    if (fifo_error.starts_with("cannot run")) {
      r.error = fifo_error + " (package rt-tests: apt install rt-tests)";
      std::filesystem::remove_all(dir);
      return r;
    }
    s = attempt(false);
    sched = "SCHED_OTHER (SCHED_FIFO refused: " + fifo_error + ")";
    fifo = false;
  }
  if (s.status != 0 || !std::filesystem::exists(json_path)) {
    r.error = "cyclictest failed: " + last_line(s.stderr_text);
    std::filesystem::remove_all(dir);
    return r;
  }
  try {
    r = parse_cyclictest_json(read_file(json_path), period_us, seconds);
    r.sched = sched;
    r.fifo = fifo;
    if (r.core < 0) r.core = core;
  } catch (const Error& e) {
    r.ran = false;
    r.error = e.what();
  }
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace tandem::host
