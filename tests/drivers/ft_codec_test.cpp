#include "drivers/ft_sensor/ft_codec.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace tandem::drivers {
namespace {

std::vector<int> bytes(const CanFrame& f) {
  return {f.data.begin(), f.data.begin() + f.len};
}

TEST(FtCodec, Int16FramesByHand) {
  FtSensorConfig c;
  CanFrame a, b;
  encode_ft_sample(c, {100, -100, 5000, 1, -2, 3}, 7, 0, a, b);
  EXPECT_EQ(a.id, 0x1A0U);
  EXPECT_FALSE(a.fd);
  // 100 = 64 00, -100 = 9C FF, 5000 = 88 13, seq 07, status 00
  EXPECT_EQ(bytes(a), (std::vector<int>{0x64, 0x00, 0x9C, 0xFF, 0x88, 0x13, 0x07, 0x00}));
  EXPECT_EQ(bytes(b), (std::vector<int>{0x01, 0x00, 0xFE, 0xFF, 0x03, 0x00, 0x07, 0x00}));
  FtSensor s(c);
  EXPECT_TRUE(s.sample().stale) << "no sample yet";
  ASSERT_TRUE(s.on_frame(a));
  ASSERT_TRUE(s.on_frame(b));
  s.end_cycle();
  const FtSample x = s.sample();
  EXPECT_FALSE(x.stale);
  EXPECT_FALSE(x.saturated);
  EXPECT_DOUBLE_EQ(x.force_sensor_N[0], 2.0);  // 100 counts / 50 counts/N
  EXPECT_DOUBLE_EQ(x.force_sensor_N[1], -2.0);
  EXPECT_DOUBLE_EQ(x.force_sensor_N[2], 100.0);
  EXPECT_DOUBLE_EQ(x.torque_sensor_Nm[1], -0.002);
}

TEST(FtCodec, Int32NeedsFdFramesAndRoundTrips) {
  FtSensorConfig c;
  c.channel_bytes = 4;
  c.saturation_counts = 2'000'000'000;
  CanFrame a, b;
  encode_ft_sample(c, {-1'000'000, 2, 3, 4, 5, 6}, 200, 0, a, b);
  EXPECT_TRUE(a.fd);
  EXPECT_EQ(a.len, 14);
  EXPECT_EQ(a.data[0], 0xC0);  // -1e6 = 0xFFF0BDC0
  EXPECT_EQ(a.data[1], 0xBD);
  EXPECT_EQ(a.data[2], 0xF0);
  EXPECT_EQ(a.data[3], 0xFF);
  FtSensor s(c);
  ASSERT_TRUE(s.on_frame(a));
  ASSERT_TRUE(s.on_frame(b));
  EXPECT_DOUBLE_EQ(s.sample().force_sensor_N[0], -20000.0);
  EXPECT_EQ(s.sample().sequence, 200);
}

TEST(FtCodec, MismatchedSequenceIsNotASample) {
  FtSensorConfig c;
  CanFrame a1, b1, a2, b2;
  encode_ft_sample(c, {50, 0, 0, 0, 0, 0}, 1, 0, a1, b1);
  encode_ft_sample(c, {500, 0, 0, 0, 0, 0}, 2, 0, a2, b2);
  FtSensor s(c);
  (void)s.on_frame(a1);
  (void)s.on_frame(b2);  // B of the next sample: A of it was lost
  EXPECT_TRUE(s.sample().stale);
  (void)s.on_frame(a2);
  (void)s.on_frame(b2);
  EXPECT_DOUBLE_EQ(s.sample().force_sensor_N[0], 10.0);
}

TEST(FtCodec, StaleAfterConfiguredCycles) {
  FtSensorConfig c;
  c.stale_cycles = 3;
  CanFrame a, b;
  encode_ft_sample(c, {1, 1, 1, 1, 1, 1}, 0, 0, a, b);
  FtSensor s(c);
  (void)s.on_frame(a);
  (void)s.on_frame(b);
  s.end_cycle();
  EXPECT_FALSE(s.sample().stale);
  s.end_cycle();
  s.end_cycle();
  EXPECT_FALSE(s.sample().stale) << "two cycles without a sample";
  s.end_cycle();
  EXPECT_TRUE(s.sample().stale) << "three cycles without a sample";
}

TEST(FtCodec, SaturationFromCountsOrStatus) {
  FtSensorConfig c;
  c.saturation_counts = 30000;
  CanFrame a, b;
  FtSensor s(c);
  encode_ft_sample(c, {29999, 0, 0, 0, 0, 0}, 0, 0, a, b);
  (void)s.on_frame(a);
  (void)s.on_frame(b);
  EXPECT_FALSE(s.sample().saturated);
  encode_ft_sample(c, {0, 0, 0, 0, 0, -30000}, 1, 0, a, b);
  (void)s.on_frame(a);
  (void)s.on_frame(b);
  EXPECT_TRUE(s.sample().saturated);
  encode_ft_sample(c, {0, 0, 0, 0, 0, 0}, 2, ft_status::kSaturated | ft_status::kFault, a, b);
  (void)s.on_frame(a);
  (void)s.on_frame(b);
  EXPECT_TRUE(s.sample().saturated);
  EXPECT_TRUE(s.sample().fault);
}

TEST(FtCodec, TareRemovesCurrentReading) {
  FtSensorConfig c;
  CanFrame a, b;
  FtSensor s(c);
  encode_ft_sample(c, {250, -50, 0, 1000, 0, 0}, 0, 0, a, b);
  (void)s.on_frame(a);
  (void)s.on_frame(b);
  s.tare();
  EXPECT_DOUBLE_EQ(s.sample().force_sensor_N[0], 0.0);
  EXPECT_DOUBLE_EQ(s.sample().torque_sensor_Nm[0], 0.0);
  encode_ft_sample(c, {300, -50, 0, 1000, 0, 0}, 1, 0, a, b);
  (void)s.on_frame(a);
  (void)s.on_frame(b);
  EXPECT_DOUBLE_EQ(s.sample().force_sensor_N[0], 1.0);
  const CanFrame t = s.encode_tare_command();
  EXPECT_EQ(t.id, 0x1A2U);
  EXPECT_EQ(bytes(t), (std::vector<int>{0x01}));
}

}  // namespace
}  // namespace tandem::drivers
