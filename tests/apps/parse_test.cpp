#include "schema/parse.hpp"

#include <gtest/gtest.h>

namespace tandem::apps {
namespace {

TEST(ParseDoubles, ParsesList) {
  const auto v = parse_doubles("0,-1.5,2e-3", "--q");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[1], -1.5);
  EXPECT_DOUBLE_EQ(v[2], 2e-3);
}

TEST(ParseDoubles, RejectsBadInput) {
  EXPECT_THROW((void)parse_doubles("", "--q"), UsageError);
  EXPECT_THROW((void)parse_doubles("1,,2", "--q"), UsageError);
  EXPECT_THROW((void)parse_doubles("1,2x", "--q"), UsageError);
  EXPECT_THROW((void)parse_doubles("1,nan", "--q"), UsageError);
  EXPECT_THROW((void)parse_doubles("inf", "--q"), UsageError);
  EXPECT_THROW((void)parse_doubles("1,2", "--q", 3), UsageError);
}

TEST(ParseDoubles, MessageNamesOptionAndItem) {
  try {
    (void)parse_doubles("1,abc", "--qd");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--qd: item 2 'abc' is not a number");
  }
}

}  // namespace
}  // namespace tandem::apps
