// Unit tests of the gains table and of the whole-request value check.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "gains/request.hpp"
#include "gains/table.hpp"

namespace tandem {
namespace {

gains::GainsRequest set_request(std::vector<std::string> names, std::vector<double> values) {
  gains::GainsRequest r;
  r.vehicle = "romeo";
  r.names = std::move(names);
  r.values = std::move(values);
  return r;
}

TEST(GainsTable, DefaultsAreInRangeAndNamesResolve) {
  const gains::GainValues d = gains::default_gains();
  for (std::size_t i = 0; i < gains::kNumGains; ++i) {
    EXPECT_GE(d[i], gains::kGainFields[i].min) << gains::kGainFields[i].name;
    EXPECT_LE(d[i], gains::kGainFields[i].max) << gains::kGainFields[i].name;
    ASSERT_TRUE(gains::find_gain(gains::kGainFields[i].name).has_value());
    EXPECT_EQ(*gains::find_gain(gains::kGainFields[i].name), i);
  }
  EXPECT_FALSE(gains::find_gain("task_kp").has_value());
  EXPECT_FALSE(gains::find_gain("").has_value());
  // THEORY.md defaults: task ω_n = 20 rad/s, arm posture ω_n = 5 rad/s.
  EXPECT_EQ(d[*gains::find_gain("task_kp_lin_1_s2")], 400.0);
  EXPECT_EQ(d[*gains::find_gain("posture_kv_arm_1_s")], 10.0);
}

TEST(GainsCheck, ValidRequestChangesOnlyTheNamedFields) {
  const gains::GainValues cur = gains::default_gains();
  const gains::GainsVerdict v =
      gains::check_gain_values(set_request({"task_kp_lin_1_s2", "force_kf"}, {350.0, 0.25}), cur, false);
  ASSERT_TRUE(v.ok()) << v.detail;
  for (std::size_t i = 0; i < gains::kNumGains; ++i) {
    const std::string_view n = gains::kGainFields[i].name;
    const double want = n == "task_kp_lin_1_s2" ? 350.0 : n == "force_kf" ? 0.25 : cur[i];
    EXPECT_EQ(v.next[i], want) << n;
  }
}

struct BadCase {
  const char* what;
  std::vector<std::string> names;
  std::vector<double> values;
  gains::GainsReason reason;
  const char* field;
  bool moving;
};

TEST(GainsCheck, EveryBadRequestHasItsReasonAndChangesNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<BadCase> cases = {
      {"NaN", {"task_kv_lin_1_s"}, {nan}, gains::GainsReason::kNotFinite, "task_kv_lin_1_s", false},
      {"+inf", {"task_kv_lin_1_s"}, {inf}, gains::GainsReason::kNotFinite, "task_kv_lin_1_s", false},
      {"-inf", {"task_kv_lin_1_s"}, {-inf}, gains::GainsReason::kNotFinite, "task_kv_lin_1_s", false},
      {"below min", {"base_kv_1_s"}, {-0.5}, gains::GainsReason::kOutOfRange, "base_kv_1_s", false},
      {"above max", {"force_filter_Hz"}, {201.0}, gains::GainsReason::kOutOfRange, "force_filter_Hz", false},
      {"unknown", {"task_kp_lin_1_s2", "kp"}, {400.0, 1.0}, gains::GainsReason::kUnknownField, "kp", false},
      {"duplicate",
       {"force_kf", "force_kf"},
       {0.2, 0.25},
       gains::GainsReason::kDuplicateField,
       "force_kf",
       false},
      {"step too big",
       {"task_kp_lin_1_s2"},
       {601.0},
       gains::GainsReason::kRateLimited,
       "task_kp_lin_1_s2",
       false},
      {"at rest only",
       {"force_filter_Hz"},
       {40.0},
       gains::GainsReason::kWhileMoving,
       "force_filter_Hz",
       true},
      // All-or-nothing: the first field is fine, the second is not.
      {"partly bad",
       {"force_kf", "force_kvf_1_s"},
       {0.25, 700.0},
       gains::GainsReason::kOutOfRange,
       "force_kvf_1_s",
       false},
      {"empty", {}, {}, gains::GainsReason::kEmpty, "", false},
      {"length mismatch", {"force_kf"}, {}, gains::GainsReason::kTruncated, "", false},
  };
  const gains::GainValues cur = gains::default_gains();
  for (const BadCase& c : cases) {
    const gains::GainsVerdict v = gains::check_gain_values(set_request(c.names, c.values), cur, c.moving);
    EXPECT_EQ(v.reason, c.reason) << c.what << ": " << gains::reason_name(v.reason) << " " << v.detail;
    EXPECT_EQ(v.field, c.field) << c.what;
    EXPECT_EQ(v.next, cur) << c.what << ": a refused request must not change any gain";
    EXPECT_FALSE(v.detail.empty()) << c.what;
  }
}

TEST(GainsCheck, AtRestOnlyFieldsMayChangeAtRestAndBeRepeatedWhileMoving) {
  const gains::GainValues cur = gains::default_gains();
  EXPECT_TRUE(gains::check_gain_values(set_request({"force_filter_Hz"}, {40.0}), cur, false).ok());
  // Sending the value it already has is not a change.
  EXPECT_TRUE(gains::check_gain_values(set_request({"force_filter_Hz"}, {30.0}), cur, true).ok());
  // max_step == 0 means no step limit: a big at-rest change is fine.
  EXPECT_TRUE(gains::check_gain_values(set_request({"force_filter_Hz"}, {190.0}), cur, false).ok());
  // Exactly max_step is allowed, just above is not.
  EXPECT_TRUE(gains::check_gain_values(set_request({"task_kp_lin_1_s2"}, {600.0}), cur, true).ok());
  EXPECT_EQ(gains::check_gain_values(set_request({"task_kp_lin_1_s2"}, {600.001}), cur, true).reason,
            gains::GainsReason::kRateLimited);
}

TEST(GainsCheck, ReasonNamesAreDistinct) {
  std::vector<std::string_view> seen;
  for (int r = 0; r <= static_cast<int>(gains::GainsReason::kNoRt); ++r) {
    const std::string_view n = gains::reason_name(static_cast<gains::GainsReason>(r));
    EXPECT_NE(n, "unknown_reason") << r;
    for (const std::string_view s : seen) {
      EXPECT_NE(s, n);
    }
    seen.push_back(n);
  }
  EXPECT_TRUE(gains::is_auth_failure(gains::GainsReason::kReplayed));
  EXPECT_FALSE(gains::is_auth_failure(gains::GainsReason::kOutOfRange));
}

// docs/lcm.md repeats the table for readers; it must not drift from the code.
TEST(GainsTable, DocumentationTableMatchesTheCode) {
  std::ifstream f("docs/lcm.md");  // ctest runs in the project root
  ASSERT_TRUE(f) << "docs/lcm.md not found";
  std::string line;
  std::size_t rows = 0;
  while (std::getline(f, line)) {
    if (line.rfind("| `", 0) != 0) {
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string c;
    while (std::getline(ss, c, '|')) {
      cells.push_back(
          c.substr(c.find_first_not_of(' '), c.find_last_not_of(' ') - c.find_first_not_of(' ') + 1));
    }
    if (cells.size() != 7) {
      continue;  // another table (channels)
    }
    const std::string name = cells[0].substr(1, cells[0].size() - 2);
    const auto idx = gains::find_gain(name);
    ASSERT_TRUE(idx.has_value()) << "docs/lcm.md lists unknown gain " << name;
    const gains::GainField& g = gains::kGainFields[*idx];
    EXPECT_EQ(std::stod(cells[2]), g.min) << name;
    EXPECT_EQ(std::stod(cells[3]), g.max) << name;
    EXPECT_EQ(std::stod(cells[4]), g.default_value) << name;
    EXPECT_EQ(cells[5], g.may_change_while_moving ? "yes" : "no") << name;
    EXPECT_EQ(g.max_step == 0.0 ? "–" : cells[6], cells[6]) << name;
    if (g.max_step != 0.0) {
      EXPECT_EQ(std::stod(cells[6]), g.max_step) << name;
    }
    ++rows;
  }
  EXPECT_EQ(rows, gains::kNumGains) << "docs/lcm.md must list every gain once";
}

// Issue 16: the per-request step was no rate limit (400 -> 2400 in ten
// requests, 0.6 s). The RT thread's slew: at most max_step per second.
TEST(GainsTable, TheRunningSetSlewsAtMaxStepPerSecond) {
  const auto kp = static_cast<std::size_t>(gains::Gain::task_kp_lin_1_s2);
  const auto filt = static_cast<std::size_t>(gains::Gain::force_filter_Hz);
  gains::GainValues running = gains::default_gains();
  gains::GainValues target = running;
  EXPECT_FALSE(gains::slew_towards(running, target, 1e-3)) << "nothing to do";
  target[kp] = 2400.0;  // max_step 200: 10 s at 1 kHz
  target[filt] = 60.0;  // max_step 0 (at rest only): at once
  ASSERT_TRUE(gains::slew_towards(running, target, 1e-3));
  EXPECT_EQ(running[filt], 60.0);
  EXPECT_DOUBLE_EQ(running[kp], 400.2);
  for (int c = 1; c < 1000; ++c) (void)gains::slew_towards(running, target, 1e-3);
  EXPECT_NEAR(running[kp], 600.0, 1e-9) << "1 s: one max_step";
  int cycles = 1000;
  while (gains::slew_towards(running, target, 1e-3)) ++cycles;
  EXPECT_EQ(running[kp], 2400.0) << "ends exactly on the target";
  EXPECT_NEAR(cycles, 10'000, 1) << "2000 / 200 per s = 10 s";
  target[kp] = 2399.99;  // a step below the per-cycle limit: taken whole
  ASSERT_TRUE(gains::slew_towards(running, target, 1e-3));
  EXPECT_EQ(running[kp], 2399.99);
}

}  // namespace
}  // namespace tandem
