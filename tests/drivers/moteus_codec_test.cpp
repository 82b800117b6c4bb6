#include "drivers/motor/moteus_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <utility>
#include <vector>

namespace tandem::drivers {
namespace {

std::vector<int> bytes(const CanFrame& f) {
  return {f.data.begin(), f.data.begin() + f.len};
}

/// A drive's reply as it arrives: classical id layout, FD payload.
CanFrame reply_frame(std::uint32_t id, std::initializer_list<std::uint8_t> payload, std::uint8_t poison = 0) {
  CanFrame f;
  f.id = id;
  f.extended = id > 0x7FFU;
  f.fd = true;
  f.brs = true;
  f.data.fill(poison);
  for (const std::uint8_t b : payload) f.data[f.len++] = b;
  return f;
}

bool same(const MoteusState& a, const MoteusState& b) {
  return a.has == b.has && a.mode == b.mode && a.fault == b.fault && a.position_rev == b.position_rev &&
         a.velocity_rev_s == b.velocity_rev_s && a.torque_Nm == b.torque_Nm;
}

constexpr std::uint8_t kAll = MoteusState::kHasMode | MoteusState::kHasPosition | MoteusState::kHasVelocity |
                              MoteusState::kHasTorque | MoteusState::kHasFault;

TEST(MoteusCodec, CommandFrameByHand) {
  MoteusCommand c;
  c.run = true;
  c.ff_torque_Nm = 1.5;  // int16 150 (0.01 N m)
  c.watchdog_s = 0.05;   // int16 50 (1 ms)
  const CanFrame f = encode_moteus_command(0, 1, c);
  EXPECT_EQ(f.id, 0x8001U);
  EXPECT_TRUE(f.extended);
  EXPECT_TRUE(f.fd);
  EXPECT_TRUE(f.brs);
  // The notes' (2.9) frame: the same mode write, torque and scales as
  // int16, the watchdog write of its "optional extras"; the query reads
  // position, velocity and torque as float.
  EXPECT_EQ(bytes(f),
            (std::vector<int>{0x01, 0x00, 0x0a,                                // mode = 10
                              0x07, 0x22, 0x96, 0x00, 0x00, 0x00, 0x00, 0x00,  // 1.5 N m, kp, kd scale 0
                              0x05, 0x27, 0x32, 0x00,                          // watchdog 50 ms
                              0x11, 0x00, 0x1f, 0x01, 0x11, 0x0f,  // read mode, pos/vel/torque, fault
                              0x50, 0x50, 0x50}));                 // 21 -> 24 bytes
}

TEST(MoteusCodec, StopWritesOnlyTheMode) {
  MoteusCommand c;
  c.run = false;
  c.ff_torque_Nm = 3.0;
  const CanFrame f = encode_moteus_command(2, 5, c);
  EXPECT_EQ(f.id, 0x8205U);
  EXPECT_EQ(bytes(f),
            (std::vector<int>{0x01, 0x00, 0x00, 0x11, 0x00, 0x1f, 0x01, 0x11, 0x0f, 0x50, 0x50, 0x50}));
  c.query = false;
  const CanFrame quiet = encode_moteus_command(2, 5, c);
  EXPECT_EQ(quiet.id, 0x0205U) << "no reply bit";
  EXPECT_TRUE(quiet.extended);
  EXPECT_EQ(bytes(quiet), (std::vector<int>{0x01, 0x00, 0x00}));
}

TEST(MoteusCodec, NonFiniteTorqueIsSentAsZero) {
  MoteusCommand c;
  c.run = true;
  c.ff_torque_Nm = std::nan("");
  MoteusRequest q;
  ASSERT_TRUE(decode_moteus_request(encode_moteus_command(0, 1, c), q));
  EXPECT_TRUE(q.writes_ff_torque);
  EXPECT_EQ(q.ff_torque_Nm, 0.0);
}

TEST(MoteusCodec, DocumentationExampleReply) {
  // can.md: `rcv 100 2404000a005000000170ff230d181400`
  const CanFrame f = reply_frame(0x100, {0x24, 0x04, 0x00, 0x0a, 0x00, 0x50, 0x00, 0x00, 0x01, 0x70, 0xff,
                                         0x23, 0x0d, 0x18, 0x14, 0x00});
  std::uint8_t servo = 0;
  MoteusState s;
  ASSERT_TRUE(decode_moteus_reply(f, 0, servo, s));
  EXPECT_EQ(servo, 1);
  EXPECT_EQ(s.has, kAll) << "voltage (0x00d) and temperature (0x00e) skipped";
  EXPECT_EQ(s.mode, moteus_mode::kPosition);
  EXPECT_DOUBLE_EQ(s.position_rev, 0.008);    // 80 * 0.0001
  EXPECT_DOUBLE_EQ(s.velocity_rev_s, 0.064);  // 256 * 0.00025
  EXPECT_DOUBLE_EQ(s.torque_Nm, -1.44);       // -144 * 0.01
  EXPECT_EQ(s.fault, 0);
}

TEST(MoteusCodec, NotesExampleReply) {
  const CanFrame f = reply_frame(0x100, {0x24, 0x04, 0x00, 0x0a, 0x00, 0xc4, 0x09, 0x30, 0xf8, 0x94, 0x00,
                                         0x21, 0x0f, 0x00, 0x50, 0x50});
  std::uint8_t servo = 0;
  MoteusState s;
  ASSERT_TRUE(decode_moteus_reply(f, 0, servo, s));
  EXPECT_EQ(s.has, kAll);
  EXPECT_EQ(s.mode, 10);
  EXPECT_DOUBLE_EQ(s.position_rev, 0.25);
  EXPECT_DOUBLE_EQ(s.velocity_rev_s, -0.5);
  EXPECT_DOUBLE_EQ(s.torque_Nm, 1.48);
  EXPECT_EQ(s.fault, 0);
}

TEST(MoteusCodec, DocumentationExampleRequest) {
  // can.md: `can send 8001 01000a07206000200150ff140400130d`
  const CanFrame f = reply_frame(0x8001, {0x01, 0x00, 0x0a, 0x07, 0x20, 0x60, 0x00, 0x20, 0x01, 0x50, 0xff,
                                          0x14, 0x04, 0x00, 0x13, 0x0d});
  MoteusRequest q;
  ASSERT_TRUE(decode_moteus_request(f, q));
  EXPECT_EQ(q.source, 0);
  EXPECT_EQ(q.dest, 1);
  EXPECT_TRUE(q.reply);
  EXPECT_TRUE(q.writes_mode);
  EXPECT_EQ(q.mode, 10);
  EXPECT_TRUE(q.writes_ff_torque);
  EXPECT_DOUBLE_EQ(q.ff_torque_Nm, -1.76);  // 0xff50 (the doc says 1.76: a sign typo)
  EXPECT_EQ(q.kp_scale, 1.0);
  EXPECT_EQ(q.kd_scale, 1.0);
  EXPECT_FALSE(q.writes_watchdog);
  EXPECT_EQ(q.reads, kAll) << "0x00d..0x00f covers the fault";
}

TEST(MoteusCodec, CommandRoundTripsThroughTheDriveEnd) {
  MoteusCommand c;
  c.run = true;
  c.ff_torque_Nm = -2.25;
  c.watchdog_s = 0.1;
  MoteusRequest q;
  ASSERT_TRUE(decode_moteus_request(encode_moteus_command(3, 7, c), q));
  EXPECT_EQ(q.source, 3);
  EXPECT_EQ(q.dest, 7);
  EXPECT_TRUE(q.reply);
  EXPECT_TRUE(q.writes_mode);
  EXPECT_EQ(q.mode, moteus_mode::kPosition);
  EXPECT_TRUE(q.writes_ff_torque);
  EXPECT_NEAR(q.ff_torque_Nm, -2.25, 1e-12);  // int16, 0.01 N m per count
  EXPECT_EQ(q.kp_scale, 0.0);
  EXPECT_EQ(q.kd_scale, 0.0);
  EXPECT_TRUE(q.writes_watchdog);
  EXPECT_NEAR(q.watchdog_s, 0.1, 1e-12);  // int16, 1 ms per count
  EXPECT_EQ(q.reads, kAll);

  c.run = false;
  c.query = false;
  ASSERT_TRUE(decode_moteus_request(encode_moteus_command(3, 7, c), q));
  EXPECT_FALSE(q.reply);
  EXPECT_TRUE(q.writes_mode);
  EXPECT_EQ(q.mode, moteus_mode::kStopped);
  EXPECT_FALSE(q.writes_ff_torque);
  EXPECT_FALSE(q.writes_watchdog);
  EXPECT_EQ(q.kp_scale, 1.0);
  EXPECT_EQ(q.reads, 0);
}

TEST(MoteusCodec, RequestIntegerWritesAreScaledByType) {
  // int16 watchdog 50 ms, int8 kp scale 127 (= 1.0), int32 kd scale -2^31+1 (= -1.0), int16 torque NaN code
  const CanFrame f = reply_frame(0x0001, {0x05, 0x27, 0x32, 0x00, 0x01, 0x23, 0x7f, 0x09, 0x24, 0x01, 0x00,
                                          0x00, 0x80, 0x05, 0x22, 0x00, 0x80});
  MoteusRequest q;
  ASSERT_TRUE(decode_moteus_request(f, q));
  EXPECT_FALSE(q.reply);
  EXPECT_FALSE(q.writes_mode);
  EXPECT_DOUBLE_EQ(q.watchdog_s, 0.05);
  EXPECT_DOUBLE_EQ(q.kp_scale, 1.0);
  EXPECT_DOUBLE_EQ(q.kd_scale, -1.0);
  EXPECT_TRUE(q.writes_ff_torque);
  EXPECT_TRUE(std::isnan(q.ff_torque_Nm)) << "the NaN code is 'unset', not a torque";
}

TEST(MoteusCodec, RequestReadRanges) {
  MoteusRequest q;
  // read float x5 from 0x002 (varuint count): velocity, torque; nothing up to 0x006
  ASSERT_TRUE(decode_moteus_request(reply_frame(0x8001, {0x1c, 0x05, 0x02}), q));
  EXPECT_EQ(q.reads, MoteusState::kHasVelocity | MoteusState::kHasTorque);
  // read int8 x 2^28 from 0x000: every register (a count no payload could answer, but well formed)
  ASSERT_TRUE(decode_moteus_request(reply_frame(0x8001, {0x10, 0x80, 0x80, 0x80, 0x80, 0x01, 0x00}), q));
  EXPECT_EQ(q.reads, kAll);
  ASSERT_TRUE(decode_moteus_request(reply_frame(0x8001, {0x10, 0x00, 0x00}), q));
  EXPECT_EQ(q.reads, 0) << "count 0";
}

TEST(MoteusCodec, MalformedRequestsAreRefused) {
  MoteusRequest q;
  q.dest = 42;
  EXPECT_FALSE(decode_moteus_request(reply_frame(0x8001, {0x21, 0x00, 0x0a}), q)) << "a reply subframe";
  EXPECT_FALSE(decode_moteus_request(reply_frame(0x8001, {0x30, 0x22, 0x01}), q)) << "an error subframe";
  EXPECT_FALSE(decode_moteus_request(reply_frame(0x8001, {0x0d, 0x22, 0x00, 0x00}), q)) << "float cut short";
  EXPECT_FALSE(decode_moteus_request(reply_frame(0x8001, {0x11}), q)) << "no register";
  EXPECT_FALSE(decode_moteus_request(reply_frame(0x8081, {0x01, 0x00, 0x00}), q)) << "id bit 7";
  CanFrame err = reply_frame(0x8001, {0x01, 0x00, 0x00});
  err.error = true;
  EXPECT_FALSE(decode_moteus_request(err, q));
  EXPECT_EQ(q.dest, 42) << "left alone";
}

TEST(MoteusCodec, ReplyRoundTrip) {
  MoteusState s;
  s.has = kAll;
  s.mode = moteus_mode::kPosition;
  s.fault = 33;
  s.position_rev = -12.375;
  s.velocity_rev_s = 4.5;
  s.torque_Nm = 0.25;
  const CanFrame f = encode_moteus_reply(1, 0, s);
  EXPECT_EQ(f.id, 0x100U);
  EXPECT_FALSE(f.extended);
  EXPECT_TRUE(f.fd);
  ASSERT_EQ(f.len, 20);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x21, 0x00, 0x0a, 0x2f, 0x01, 0x00, 0x00, 0x46, 0xc1, 0x00,
                                        0x00, 0x90, 0x40, 0x00, 0x00, 0x80, 0x3e, 0x21, 0x0f, 0x21}));
  std::uint8_t servo = 0;
  MoteusState d;
  ASSERT_TRUE(decode_moteus_reply(f, 0, servo, d));
  EXPECT_EQ(servo, 1);
  EXPECT_TRUE(same(s, d));
}

TEST(MoteusCodec, PartialReplyRoundTrip) {
  MoteusState s;
  s.has = MoteusState::kHasPosition | MoteusState::kHasTorque;
  s.position_rev = 1.0;
  s.torque_Nm = -3.0;
  const CanFrame f = encode_moteus_reply(9, 4, s);
  EXPECT_EQ(f.id, 0x904U);
  EXPECT_TRUE(f.extended) << "does not fit 11 bits";
  EXPECT_EQ(bytes(f),
            (std::vector<int>{0x2d, 0x01, 0x00, 0x00, 0x80, 0x3f, 0x2d, 0x03, 0x00, 0x00, 0x40, 0xc0}));
  std::uint8_t servo = 0;
  MoteusState d;
  ASSERT_TRUE(decode_moteus_reply(f, 4, servo, d));
  EXPECT_EQ(servo, 9);
  EXPECT_TRUE(same(s, d));

  s.has = 0;
  const CanFrame empty = encode_moteus_reply(9, 4, s);
  EXPECT_EQ(empty.len, 0);
  EXPECT_FALSE(decode_moteus_reply(empty, 4, servo, d)) << "no reply subframe";
}

TEST(MoteusCodec, VaruintCountsAndRegisters) {
  std::uint8_t servo = 0;
  MoteusState s;
  // reply int8, count 4 follows, from 0x000: mode 10, 0.05 rev, -0.5 rev/s, 1.5 N m
  ASSERT_TRUE(
      decode_moteus_reply(reply_frame(0x100, {0x20, 0x04, 0x00, 0x0a, 0x05, 0xfb, 0x03}), 0, servo, s));
  EXPECT_EQ(s.has, kAll & ~MoteusState::kHasFault);
  EXPECT_EQ(s.mode, 10);
  EXPECT_DOUBLE_EQ(s.position_rev, 0.05);
  EXPECT_DOUBLE_EQ(s.velocity_rev_s, -0.5);
  EXPECT_DOUBLE_EQ(s.torque_Nm, 1.5);
  // float at 0x100 (`80 02`, skipped), then position 1.0 at register 1 spelled in two bytes (`81 00`)
  ASSERT_TRUE(decode_moteus_reply(reply_frame(0x100, {0x2d, 0x80, 0x02, 0x00, 0x00, 0x80, 0x3f, 0x2d, 0x81,
                                                      0x00, 0x00, 0x00, 0x80, 0x3f}),
                                  0, servo, s));
  EXPECT_EQ(s.has, MoteusState::kHasPosition);
  EXPECT_EQ(s.position_rev, 1.0);
  // int32 x3 from 0x001 with a two-byte count: 1.0 rev, -0.5 rev/s, 2.0 N m
  ASSERT_TRUE(decode_moteus_reply(reply_frame(0x100, {0x28, 0x83, 0x00, 0x01, 0xa0, 0x86, 0x01, 0x00, 0xb0,
                                                      0x3c, 0xff, 0xff, 0xd0, 0x07, 0x00, 0x00}),
                                  0, servo, s));
  EXPECT_DOUBLE_EQ(s.position_rev, 1.0);
  EXPECT_DOUBLE_EQ(s.velocity_rev_s, -0.5);
  EXPECT_DOUBLE_EQ(s.torque_Nm, 2.0);
  // a five-byte varuint register (0) is the longest there is
  ASSERT_TRUE(
      decode_moteus_reply(reply_frame(0x100, {0x21, 0x80, 0x80, 0x80, 0x80, 0x00, 0x0a}), 0, servo, s));
  EXPECT_EQ(s.has, MoteusState::kHasMode);
  EXPECT_EQ(s.mode, 10);
}

TEST(MoteusCodec, NopsAndErrorSubframesAreSkipped) {
  std::uint8_t servo = 0;
  MoteusState s;
  // a NOP, a write error (reg 0x022, error 1), mode 10, NOPs, fault 33 (int16)
  ASSERT_TRUE(decode_moteus_reply(
      reply_frame(0x100, {0x50, 0x30, 0x22, 0x01, 0x21, 0x00, 0x0a, 0x50, 0x50, 0x25, 0x0f, 0x21, 0x00}), 0,
      servo, s));
  EXPECT_EQ(s.has, MoteusState::kHasMode | MoteusState::kHasFault);
  EXPECT_EQ(s.fault, 33);
  EXPECT_FALSE(decode_moteus_reply(reply_frame(0x100, {0x31, 0x80, 0x02, 0x05, 0x50}), 0, servo, s))
      << "a read error alone is no reply";
}

TEST(MoteusCodec, MalformedRepliesAreRefused) {
  std::uint8_t servo = 99;
  MoteusState s;
  s.mode = 42;
  const auto refused = [&](const CanFrame& f, std::uint8_t source = 0) {
    return !decode_moteus_reply(f, source, servo, s);
  };
  EXPECT_TRUE(refused(reply_frame(0x100, {0x2d, 0x01, 0x00, 0x00, 0x80}))) << "float cut short";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x24, 0x04, 0x00, 0x0a, 0x00}))) << "4 int16 announced, 1 there";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x21, 0x00, 0x0a, 0x40, 0x00}))) << "unknown opcode";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x21, 0x00, 0x0a, 0x01, 0x00, 0x0a}))) << "a write";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x21, 0x80, 0x80, 0x80, 0x80, 0x80, 0x00, 0x0a})))
      << "6-byte varuint";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x21, 0x80}))) << "varuint cut short";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x20}))) << "count missing";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x30, 0x22}))) << "error number missing";
  EXPECT_TRUE(refused(reply_frame(0x100, {}))) << "empty";
  EXPECT_TRUE(refused(reply_frame(0x100, {0x50, 0x50}))) << "padding only";
  const CanFrame good = reply_frame(0x102, {0x21, 0x00, 0x0a});
  EXPECT_TRUE(refused(good, 0)) << "to host 2, not 0";
  EXPECT_FALSE(refused(good, 2));
  servo = 99;
  s.mode = 42;
  EXPECT_TRUE(refused(reply_frame(0x8100, {0x21, 0x00, 0x0a}))) << "reply bit: a request";
  EXPECT_TRUE(refused(reply_frame(0x180, {0x21, 0x00, 0x0a}))) << "id bit 7";
  CanFrame err = reply_frame(0x100, {0x21, 0x00, 0x0a});
  err.error = true;
  EXPECT_TRUE(refused(err));
  EXPECT_EQ(servo, 99) << "left alone";
  EXPECT_EQ(s.mode, 42);
}

TEST(MoteusCodec, NeverReadsPastLen) {
  const std::vector<std::uint8_t> doc{0x24, 0x04, 0x00, 0x0a, 0x00, 0x50, 0x00, 0x00,
                                      0x01, 0x70, 0xff, 0x23, 0x0d, 0x18, 0x14, 0x00};
  for (std::uint8_t len = 0; len <= doc.size(); ++len) {
    std::vector<std::pair<bool, MoteusState>> results;
    for (const std::uint8_t poison : std::initializer_list<std::uint8_t>{0x00, 0xff, 0x21, 0x50}) {
      CanFrame f = reply_frame(0x100, {}, poison);
      for (std::uint8_t i = 0; i < len; ++i) f.data[i] = doc[i];
      f.len = len;
      // and the rest of the real frame past len, for the first poison
      if (poison == 0x00)
        for (std::size_t i = len; i < doc.size(); ++i) f.data[i] = doc[i];
      std::uint8_t servo = 0;
      MoteusState s;
      const bool ok = decode_moteus_reply(f, 0, servo, s);
      results.emplace_back(ok, s);
      MoteusRequest q;
      EXPECT_EQ(decode_moteus_request(f, q), len == 0) << "replies are no request; nothing is one";
    }
    for (const auto& [ok, s] : results) {
      EXPECT_EQ(ok, results[0].first) << "len " << int{len};
      EXPECT_TRUE(same(s, results[0].second)) << "len " << int{len};
    }
    // a whole first subframe (11 bytes) decodes; any cut inside a subframe does not
    EXPECT_EQ(results[0].first, len == 11 || len == 16) << "len " << int{len};
  }
}

TEST(MoteusCodec, NanCodesLeaveTheHasBitClear) {
  std::uint8_t servo = 0;
  MoteusState s;
  // int16 x2 from 0x001: position 0x8000 (NaN), velocity -144 * 0.00025; int8 mode 0x80; float torque NaN
  ASSERT_TRUE(decode_moteus_reply(reply_frame(0x100, {0x26, 0x01, 0x00, 0x80, 0x70, 0xff, 0x21, 0x00, 0x80,
                                                      0x2d, 0x03, 0x00, 0x00, 0xc0, 0x7f}),
                                  0, servo, s));
  EXPECT_EQ(s.has, MoteusState::kHasVelocity);
  EXPECT_DOUBLE_EQ(s.velocity_rev_s, -0.036);
  EXPECT_EQ(s.position_rev, 0.0);
}

TEST(MoteusCodec, ModeOutsideTheEnumerationReadsAsUnknown) {
  std::uint8_t servo = 0;
  MoteusState s;
  // int16 mode 300, int8 fault -1
  ASSERT_TRUE(
      decode_moteus_reply(reply_frame(0x100, {0x25, 0x00, 0x2c, 0x01, 0x21, 0x0f, 0xff}), 0, servo, s));
  EXPECT_EQ(s.has, MoteusState::kHasMode | MoteusState::kHasFault);
  EXPECT_EQ(s.mode, 127);
  EXPECT_EQ(s.fault, 127);
  // float mode 12.0 is mode 12
  ASSERT_TRUE(decode_moteus_reply(reply_frame(0x100, {0x2d, 0x00, 0x00, 0x00, 0x40, 0x41}), 0, servo, s));
  EXPECT_EQ(s.mode, moteus_mode::kZeroVelocity);
}

}  // namespace
}  // namespace tandem::drivers
