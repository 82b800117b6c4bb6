#include "drivers/can/candump.hpp"

#include <gtest/gtest.h>

#include <string>

namespace tandem::drivers {
namespace {

std::string line(const CanFrame& f) {
  char buf[kCandumpLineMax];
  const std::size_t n = format_candump(f, "can0", buf);
  EXPECT_EQ(n, std::string(buf).size());
  return buf;
}

TEST(Candump, LogFormatLines) {
  // Expected lines written by hand from can-utils' lib.c (sprint_canframe).
  CanFrame f;
  f.id = 0x123;
  f.len = 4;
  f.data[0] = 0xDE;
  f.data[1] = 0xAD;
  f.data[2] = 0xBE;
  f.data[3] = 0xEF;
  f.stamp_ns = 1'436'509'052'249'713'000;
  EXPECT_EQ(line(f), "(1436509052.249713) can0 123#DEADBEEF");
  f.extended = true;
  f.id = 0x1ABCD;
  f.len = 1;
  f.stamp_ns = 5'000'001'000;
  EXPECT_EQ(line(f), "(5.000001) can0 0001ABCD#DE");
  CanFrame fd;
  fd.id = 0x181;
  fd.fd = true;
  fd.brs = true;
  fd.len = 12;
  fd.data.fill(0xA5);
  EXPECT_EQ(line(fd), "(0.000000) can0 181##1A5A5A5A5A5A5A5A5A5A5A5A5");
  CanFrame e;
  e.error = true;
  e.id = 0x208;  // protocol violation + counters
  e.len = 8;
  e.data[3] = 0x08;
  EXPECT_EQ(line(e), "(0.000000) can0 20000208#0000000800000000");
  CanFrame empty;
  empty.id = 0x80;
  EXPECT_EQ(line(empty), "(0.000000) can0 080#");
}

}  // namespace
}  // namespace tandem::drivers
