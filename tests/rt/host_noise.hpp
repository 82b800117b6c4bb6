// What the tests that run the real loop need to know about the host
// (docs/rt.md, "Overrun policy on a non-real-time host"):
//  - host_overrun_limit(): the one overrun policy of tests and demos, derived
//    from the host by scripts/host-check (cached per build directory);
//  - report_host_too_noisy(): a real-time check could not be judged on this
//    host. The test still runs and asserts its functional part; if every test
//    of the binary passed, the process then exits 77, which ctest reports as
//    skipped (SKIP_RETURN_CODE, toolchain/TandemTesting.cmake) and
//    scripts/test names in its summary. A failure is never turned into a skip.
// Needs TANDEM_SOURCE_DIR and TANDEM_BINARY_DIR (the build directory).
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace tandem::rt::testing {

inline constexpr int kSkipReturnCode = 77;

/// The shared-host limit of consecutive overruns, or nullopt on a real-time
/// host (strict: the vehicle file's rt.overrun_limit applies).
inline std::optional<int> host_overrun_limit() {
  const std::string cmd = std::string(TANDEM_SOURCE_DIR) + "/scripts/host-check --cache " +
                          TANDEM_BINARY_DIR + "/host-check.json --max-age-s 14400 --print overrun-limit 2>&1";
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    (void)::pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (out == "strict") return std::nullopt;
  char* end = nullptr;
  const long v = std::strtol(out.c_str(), &end, 10);
  if (end == out.c_str() || *end != '\0' || v <= 0) {
    std::printf("host-check gave no overrun policy ('%s'): using the shared-host floor 1000\n", out.c_str());
    return 1000;
  }
  return static_cast<int>(v);
}

/// `--overrun-limit N` for tandem-rt, or nothing on a real-time host.
inline std::vector<std::string> overrun_limit_args() {
  const auto n = host_overrun_limit();
  if (!n) return {};
  return {"--overrun-limit", std::to_string(*n)};
}

namespace detail {
inline std::atomic<bool>& host_noisy_flag() {
  static std::atomic<bool> f{false};
  return f;
}

/// Exits 77 at the end of a passing run in which a test reported the host
/// too noisy; installed once by the first report.
class NoisyHostExit final : public ::testing::EmptyTestEventListener {
  void OnTestProgramEnd(const ::testing::UnitTest& u) override {
    if (u.Passed() && host_noisy_flag().load()) {
      std::printf("SKIPPED (exit %d): host too noisy for a real-time check; the functional checks passed\n",
                  kSkipReturnCode);
      std::fflush(stdout);
      std::_Exit(kSkipReturnCode);
    }
  }
};
}  // namespace detail

/// Prints "host too noisy: <figure>" and marks the run as skipped-if-passed.
inline void report_host_too_noisy(const std::string& figure) {
  std::printf("host too noisy: %s\n", figure.c_str());
  std::fflush(stdout);
  if (!detail::host_noisy_flag().exchange(true)) {
    ::testing::UnitTest::GetInstance()->listeners().Append(new detail::NoisyHostExit);
  }
}

}  // namespace tandem::rt::testing
