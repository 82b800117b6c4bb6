#include "schema/parse.hpp"

#include <gtest/gtest.h>

namespace tandem {
namespace {

TEST(ParseDoubles, ParsesList) {
  const auto v = schema::parse_doubles("0,-1.5,2e-3", "--q");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_DOUBLE_EQ(v[1], -1.5);
  EXPECT_DOUBLE_EQ(v[2], 2e-3);
}

TEST(ParseDoubles, RejectsBadInput) {
  EXPECT_THROW((void)schema::parse_doubles("", "--q"), schema::UsageError);
  EXPECT_THROW((void)schema::parse_doubles("1,,2", "--q"), schema::UsageError);
  EXPECT_THROW((void)schema::parse_doubles("1,2x", "--q"), schema::UsageError);
  EXPECT_THROW((void)schema::parse_doubles("1,nan", "--q"), schema::UsageError);
  EXPECT_THROW((void)schema::parse_doubles("inf", "--q"), schema::UsageError);
  EXPECT_THROW((void)schema::parse_doubles("1,2", "--q", 3), schema::UsageError);
}

TEST(ParseDoubles, MessageNamesOptionAndItem) {
  try {
    (void)schema::parse_doubles("1,abc", "--qd");
    FAIL();
  } catch (const schema::UsageError& e) {
    EXPECT_STREQ(e.what(), "--qd: item 2 'abc' is not a number");
  }
}

}  // namespace
}  // namespace tandem
