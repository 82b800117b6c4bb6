#include "drivers/motor/canopen.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace tandem::drivers {
namespace {

std::vector<int> bytes(const CanFrame& f) {
  return {f.data.begin(), f.data.begin() + f.len};
}

TEST(CanOpen, NmtStartNode5ByHand) {
  const CanFrame f = encode_nmt(NmtCommand::kStart, 5);
  EXPECT_EQ(f.id, 0x000U);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x01, 0x05}));
  NmtCommand c{};
  std::uint8_t n = 0;
  ASSERT_TRUE(decode_nmt(f, c, n));
  EXPECT_EQ(c, NmtCommand::kStart);
  EXPECT_EQ(n, 5);
  EXPECT_EQ(bytes(encode_nmt(NmtCommand::kResetNode, 0)), (std::vector<int>{0x81, 0x00}));
}

TEST(CanOpen, SyncAndHeartbeat) {
  const CanFrame s = encode_sync();
  EXPECT_EQ(s.id, 0x080U);
  EXPECT_EQ(s.len, 0);
  const CanFrame h = encode_heartbeat(3, NmtState::kOperational);
  EXPECT_EQ(h.id, 0x703U);
  EXPECT_EQ(bytes(h), (std::vector<int>{0x05}));
  std::uint8_t n = 0;
  NmtState st{};
  ASSERT_TRUE(decode_heartbeat(h, n, st));
  EXPECT_EQ(n, 3);
  EXPECT_EQ(st, NmtState::kOperational);
  CanFrame toggled = encode_heartbeat(3, NmtState::kPreOperational);
  toggled.data[0] |= 0x80;  // node-guarding toggle bit is not part of the state
  ASSERT_TRUE(decode_heartbeat(toggled, n, st));
  EXPECT_EQ(st, NmtState::kPreOperational);
  EXPECT_FALSE(decode_heartbeat(encode_sync(), n, st));
}

TEST(CanOpen, EmcyByHand) {
  Emcy e;
  e.error_code = 0x2310;  // CiA 402: continuous over-current
  e.error_register = 0x03;
  e.vendor = {0xDE, 0xAD, 0xBE, 0xEF, 0x01};
  const CanFrame f = encode_emcy(4, e);
  EXPECT_EQ(f.id, 0x084U);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x10, 0x23, 0x03, 0xDE, 0xAD, 0xBE, 0xEF, 0x01}));
  Emcy back;
  ASSERT_TRUE(decode_emcy(f, 4, back));
  EXPECT_EQ(back.error_code, 0x2310);
  EXPECT_EQ(back.vendor[3], 0xEF);
  EXPECT_FALSE(decode_emcy(f, 5, back)) << "another node's EMCY";
}

TEST(CanOpen, SdoExpeditedByHand) {
  // Write 0x6060:00 = 10 (CST), 1 byte: 2F 60 60 00 0A 00 00 00.
  SdoRequest w{true, 0x6060, 0x00, 10, 1};
  CanFrame f = encode_sdo_request(2, w);
  EXPECT_EQ(f.id, 0x602U);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x2F, 0x60, 0x60, 0x00, 0x0A, 0, 0, 0}));
  SdoRequest back;
  ASSERT_TRUE(decode_sdo_request(f, 2, back));
  EXPECT_TRUE(back.write);
  EXPECT_EQ(back.size, 1);
  EXPECT_EQ(back.value, 10U);
  // Write 0x1017:00 = 100 ms, 2 bytes: 2B 17 10 00 64 00 00 00.
  f = encode_sdo_request(2, {true, 0x1017, 0, 100, 2});
  EXPECT_EQ(bytes(f), (std::vector<int>{0x2B, 0x17, 0x10, 0x00, 0x64, 0, 0, 0}));
  // Read 0x6041:00: 40 41 60 00 00 00 00 00.
  f = encode_sdo_request(2, {false, 0x6041, 0, 0, 0});
  EXPECT_EQ(bytes(f), (std::vector<int>{0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}));
  // Response: 4B 41 60 00 37 02 00 00 = 2-byte value 0x0237.
  CanFrame r;
  r.id = 0x582;
  r.len = 8;
  const std::uint8_t raw[8] = {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0x00, 0x00};
  for (int i = 0; i < 8; ++i) r.data[static_cast<std::size_t>(i)] = raw[i];
  SdoResponse rsp;
  ASSERT_TRUE(decode_sdo_response(r, 2, rsp));
  EXPECT_FALSE(rsp.abort);
  EXPECT_EQ(rsp.size, 2);
  EXPECT_EQ(rsp.value, 0x0237U);
  EXPECT_EQ(rsp.index, 0x6041);
  // Abort: 80 idx sub code(LE).
  const CanFrame a = encode_sdo_response(2, {true, false, 0x1234, 1, kSdoAbortNoObject, 0});
  EXPECT_EQ(bytes(a), (std::vector<int>{0x80, 0x34, 0x12, 0x01, 0x00, 0x00, 0x02, 0x06}));
  ASSERT_TRUE(decode_sdo_response(a, 2, rsp));
  EXPECT_TRUE(rsp.abort);
  EXPECT_EQ(rsp.value, kSdoAbortNoObject);
}

}  // namespace
}  // namespace tandem::drivers
