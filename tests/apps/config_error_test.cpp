#include "schema/config_error.hpp"

#include <gtest/gtest.h>

namespace tandem {
namespace {

TEST(ConfigIssues, ReportsEveryIssueWithFileLineFieldReasonAllowed) {
  schema::ConfigIssues issues;
  EXPECT_NO_THROW(issues.throw_if_any());
  issues.add("romeo.toml", 12, "rt.priority", "out of range: 120", "1..99");
  issues.add("romeo.toml", 0, "", "syntax error");
  try {
    issues.throw_if_any();
    FAIL();
  } catch (const schema::ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "romeo.toml:12: rt.priority: out of range: 120 (allowed: 1..99)\n"
                 "romeo.toml: syntax error");
  }
}

}  // namespace
}  // namespace tandem
