#include <gtest/gtest.h>

#include <vector>

#include "tandem/lcmt_fault.hpp"

namespace {

TEST(LcmMessages, FaultRoundTrip) {
  tandem::lcmt_fault out;
  out.stamp_us = 1'700'000'000'000'000;
  out.cycle = 123456;
  out.code = 3;
  out.fault_bits = (1LL << 3) | (1LL << 40);
  out.vehicle = "romeo";
  out.detail = "joint 4 watchdog: no TPDO for 5 cycles";
  std::vector<char> buf(static_cast<size_t>(out.getEncodedSize()));
  ASSERT_EQ(out.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));

  tandem::lcmt_fault in;
  ASSERT_EQ(in.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(in.cycle, out.cycle);
  EXPECT_EQ(in.fault_bits, out.fault_bits);
  EXPECT_EQ(in.vehicle, out.vehicle);
  EXPECT_EQ(in.detail, out.detail);

  // A truncated buffer must be refused, not read past its end.
  EXPECT_LT(in.decode(buf.data(), 0, static_cast<int>(buf.size()) - 1), 0);
}

}  // namespace
