#include "drivers/can/frame.hpp"

#include <gtest/gtest.h>

namespace tandem::drivers {
namespace {

TEST(CanFrame, FdLengthRoundsUpToValidDlc) {
  EXPECT_EQ(fd_len_to_dlc(0), 0);
  EXPECT_EQ(fd_len_to_dlc(8), 8);
  EXPECT_EQ(fd_len_to_dlc(9), 9);  // 9 bytes need the 12-byte frame
  EXPECT_EQ(fd_len_to_dlc(12), 9);
  EXPECT_EQ(fd_len_to_dlc(33), 14);
  EXPECT_EQ(fd_len_to_dlc(64), 15);
  EXPECT_EQ(fd_len_to_dlc(200), 15);
}

TEST(CanFrame, DlcToLenClassicalCapsAtEight) {
  EXPECT_EQ(dlc_to_len(15, false), 8);
  EXPECT_EQ(dlc_to_len(15, true), 64);
  for (std::uint8_t len = 0; len <= 64; ++len) {
    EXPECT_GE(dlc_to_len(fd_len_to_dlc(len), true), len);
  }
}

}  // namespace
}  // namespace tandem::drivers
