#include "drivers/motor/odrive_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace tandem::drivers {
namespace {

constexpr std::uint8_t kNode = 3;  // the node of the worked examples (issue 19 notes §3.8)

std::vector<int> bytes(const CanFrame& f) {
  return {f.data.begin(), f.data.begin() + f.len};
}

CanFrame frame(std::uint32_t id, std::vector<std::uint8_t> payload) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(payload.size());
  if (!payload.empty()) std::memcpy(f.data.data(), payload.data(), payload.size());
  return f;
}

// A decoder that reads past len sees this instead of zeros.
CanFrame poisoned(CanFrame f, std::uint8_t poison = 0xFF) {
  for (std::size_t i = f.len; i < f.data.size(); ++i) f.data[i] = poison;
  return f;
}

void expect_classical_std(const CanFrame& f, std::uint32_t id) {
  EXPECT_EQ(f.id, id);
  EXPECT_FALSE(f.extended);
  EXPECT_FALSE(f.fd);
  EXPECT_FALSE(f.brs);
  EXPECT_FALSE(f.error);
}

TEST(OdriveCodec, IdIsNodeShiftedFiveOrCommand) {
  EXPECT_EQ(odrive_id(3, odrive_cmd::kSetInputTorque), 0x06EU);
  EXPECT_EQ(odrive_id(0x3F, 0x1F), 0x7FFU);
  EXPECT_EQ(odrive_id(0x43, 0x21), odrive_id(3, 1)) << "node and cmd are masked to 6 and 5 bits";
}

TEST(OdriveCodec, SetInputTorqueByHand) {
  const CanFrame f = encode_odrive_set_input_torque(kNode, 1.5);
  expect_classical_std(f, 0x06E);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x00, 0x00, 0xC0, 0x3F, 0x00, 0x00, 0x00, 0x00}));
  double t = 0.0;
  ASSERT_TRUE(decode_odrive_set_input_torque(f, t));
  EXPECT_EQ(t, 1.5);
}

TEST(OdriveCodec, EnableAndDisableByHand) {
  const CanFrame mode =
      encode_odrive_set_controller_mode(kNode, kOdriveControlTorque, kOdriveInputPassthrough);
  expect_classical_std(mode, 0x06B);
  EXPECT_EQ(bytes(mode), (std::vector<int>{0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00}));
  const CanFrame closed = encode_odrive_set_axis_state(kNode, odrive_axis_state::kClosedLoop);
  expect_classical_std(closed, 0x067);
  EXPECT_EQ(bytes(closed), (std::vector<int>{0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
  const CanFrame idle = encode_odrive_set_axis_state(kNode, odrive_axis_state::kIdle);
  EXPECT_EQ(bytes(idle), (std::vector<int>{0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}));
}

TEST(OdriveCodec, ClearErrorsIsOneZeroByte) {
  const CanFrame f = encode_odrive_clear_errors(kNode);
  expect_classical_std(f, 0x078);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x00}));
}

TEST(OdriveCodec, EncoderEstimatesByHand) {
  const CanFrame f = frame(0x069, {0x00, 0x00, 0x20, 0x40, 0x00, 0x00, 0xA0, 0xBF});
  OdriveEncoderEstimates e;
  ASSERT_TRUE(decode_odrive_encoder_estimates(f, e));
  EXPECT_EQ(e.pos_rev, 2.5);
  EXPECT_EQ(e.vel_rev_s, -1.25);
  const CanFrame back = encode_odrive_encoder_estimates(kNode, e);
  expect_classical_std(back, 0x069);
  EXPECT_EQ(bytes(back), bytes(f));
}

TEST(OdriveCodec, TorquesByHand) {
  const CanFrame f = frame(0x07C, {0x00, 0x00, 0xC0, 0x3F, 0x33, 0x33, 0xB3, 0x3F});
  OdriveTorques t;
  ASSERT_TRUE(decode_odrive_torques(f, t));
  EXPECT_EQ(t.target_Nm, 1.5);
  EXPECT_EQ(t.estimate_Nm, static_cast<double>(1.4F));  // 0x3FB33333 is the float nearest 1.4
  const CanFrame back = encode_odrive_torques(kNode, t);
  expect_classical_std(back, 0x07C);
  EXPECT_EQ(bytes(back), bytes(f));
}

TEST(OdriveCodec, HeartbeatByHand) {
  const CanFrame f = frame(0x061, {0x00, 0x00, 0x00, 0x00, 0x08, 0x00, 0x01, 0x00});
  OdriveHeartbeat h;
  ASSERT_TRUE(decode_odrive_heartbeat(f, h));
  EXPECT_EQ(h.axis_error, 0U);
  EXPECT_EQ(h.axis_state, odrive_axis_state::kClosedLoop);
  EXPECT_EQ(h.procedure_result, 0);
  EXPECT_TRUE(h.trajectory_done);
  const CanFrame back = encode_odrive_heartbeat(kNode, h);
  expect_classical_std(back, 0x061);
  EXPECT_EQ(bytes(back), bytes(f));
}

TEST(OdriveCodec, WatchdogHeartbeatByHand) {
  // §3.8's `00 00 00 01 01 xx 00 00`; the procedure result after a disarm is not known, 0 here.
  const CanFrame f = frame(0x061, {0x00, 0x00, 0x00, 0x01, 0x01, 0x00, 0x00, 0x00});
  OdriveHeartbeat h;
  ASSERT_TRUE(decode_odrive_heartbeat(f, h));
  EXPECT_EQ(h.axis_error, odrive_error::kWatchdogTimerExpired);
  EXPECT_EQ(h.axis_state, odrive_axis_state::kIdle);
  EXPECT_FALSE(h.trajectory_done);
  EXPECT_EQ(bytes(encode_odrive_heartbeat(kNode, h)), bytes(f));
}

TEST(OdriveCodec, HeartbeatIgnoresReservedBits) {
  OdriveHeartbeat h;
  ASSERT_TRUE(decode_odrive_heartbeat(frame(0x061, {0x00, 0x00, 0x00, 0x02, 0x01, 0x03, 0xFE, 0xFF}), h));
  EXPECT_EQ(h.axis_error, odrive_error::kEstopRequested);
  EXPECT_EQ(h.procedure_result, 3);
  EXPECT_FALSE(h.trajectory_done) << "only bit 0 of byte 6 is the flag";
}

TEST(OdriveCodec, RoundTripsEveryPair) {
  for (const std::uint8_t node : {std::uint8_t{0}, std::uint8_t{17}, std::uint8_t{0x3F}}) {
    std::uint32_t state = 0;
    ASSERT_TRUE(decode_odrive_set_axis_state(encode_odrive_set_axis_state(node, 0xDEADBEEF), state));
    EXPECT_EQ(state, 0xDEADBEEFU);
    std::uint32_t control = 0, input = 0;
    ASSERT_TRUE(decode_odrive_set_controller_mode(encode_odrive_set_controller_mode(node, 3, 0x80000005),
                                                  control, input));
    EXPECT_EQ(control, 3U);
    EXPECT_EQ(input, 0x80000005U);
    double torque = 0.0;
    ASSERT_TRUE(decode_odrive_set_input_torque(encode_odrive_set_input_torque(node, -0.375), torque));
    EXPECT_EQ(torque, -0.375);

    const OdriveHeartbeat h{0x40001234, 14, 15, true};
    OdriveHeartbeat hb;
    ASSERT_TRUE(decode_odrive_heartbeat(encode_odrive_heartbeat(node, h), hb));
    EXPECT_EQ(hb.axis_error, h.axis_error);
    EXPECT_EQ(hb.axis_state, h.axis_state);
    EXPECT_EQ(hb.procedure_result, h.procedure_result);
    EXPECT_EQ(hb.trajectory_done, h.trajectory_done);
    OdriveEncoderEstimates e;
    ASSERT_TRUE(decode_odrive_encoder_estimates(encode_odrive_encoder_estimates(node, {-1e6, 1e-3}), e));
    EXPECT_EQ(e.pos_rev, static_cast<double>(-1e6F));
    EXPECT_EQ(e.vel_rev_s, static_cast<double>(1e-3F));
    OdriveTorques t;
    ASSERT_TRUE(decode_odrive_torques(encode_odrive_torques(node, {0.25, -8.0}), t));
    EXPECT_EQ(t.target_Nm, 0.25);
    EXPECT_EQ(t.estimate_Nm, -8.0);

    std::uint8_t n = 0, c = 0;
    ASSERT_TRUE(odrive_split_id(encode_odrive_clear_errors(node), n, c));
    EXPECT_EQ(n, node);
    EXPECT_EQ(c, odrive_cmd::kClearErrors);
  }
}

TEST(OdriveCodec, NonFiniteOrHugeTorqueNeverReachesTheWire) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), kInf, -kInf}) {
    const CanFrame f = encode_odrive_set_input_torque(kNode, bad);
    EXPECT_EQ(bytes(f), (std::vector<int>{0, 0, 0, 0, 0, 0, 0, 0}));
  }
  double t = 0.0;
  ASSERT_TRUE(decode_odrive_set_input_torque(encode_odrive_set_input_torque(kNode, 1e300), t));
  EXPECT_EQ(t, kFloatMax);
  ASSERT_TRUE(decode_odrive_set_input_torque(encode_odrive_set_input_torque(kNode, -1e300), t));
  EXPECT_EQ(t, -kFloatMax);
  OdriveTorques q;
  ASSERT_TRUE(decode_odrive_torques(encode_odrive_torques(kNode, {std::nan(""), 1e39}), q));
  EXPECT_EQ(q.target_Nm, 0.0);
  EXPECT_EQ(q.estimate_Nm, kFloatMax);
}

TEST(OdriveCodec, RefusesOtherCommands) {
  const CanFrame est = encode_odrive_encoder_estimates(kNode, {1.0, 2.0});
  OdriveHeartbeat h;
  OdriveTorques t;
  std::uint32_t state = 0, control = 0, input = 0;
  double torque = 0.0;
  EXPECT_FALSE(decode_odrive_heartbeat(est, h));
  EXPECT_FALSE(decode_odrive_torques(est, t));
  EXPECT_FALSE(decode_odrive_set_axis_state(est, state));
  EXPECT_FALSE(decode_odrive_set_controller_mode(est, control, input));
  EXPECT_FALSE(decode_odrive_set_input_torque(est, torque));
  OdriveEncoderEstimates e;
  EXPECT_FALSE(decode_odrive_encoder_estimates(encode_odrive_torques(kNode, {}), e));
  EXPECT_FALSE(decode_odrive_encoder_estimates(encode_odrive_set_input_torque(kNode, 1.0), e));
}

TEST(OdriveCodec, RefusesShortFrames) {
  OdriveHeartbeat h;
  OdriveEncoderEstimates e;
  OdriveTorques t;
  CanFrame hb = encode_odrive_heartbeat(kNode, {});
  CanFrame est = encode_odrive_encoder_estimates(kNode, {1.0, 2.0});
  CanFrame tq = encode_odrive_torques(kNode, {1.0, 2.0});
  for (const std::uint8_t len : {std::uint8_t{7}, std::uint8_t{4}, std::uint8_t{0}}) {
    // 7: a heartbeat holds every field, but no 0.6 firmware sends one that short.
    hb.len = est.len = tq.len = len;
    EXPECT_FALSE(decode_odrive_heartbeat(poisoned(hb), h)) << int{len};
    EXPECT_FALSE(decode_odrive_encoder_estimates(poisoned(est), e)) << int{len};
    EXPECT_FALSE(decode_odrive_torques(poisoned(tq), t)) << int{len};
  }
}

TEST(OdriveCodec, DriveEndTakesTheBytesItNeeds) {
  // §3.8 shows Set_Axis_State and Set_Input_Torque with 4 bytes; 0.5 does not check the DLC.
  std::uint32_t state = 0;
  ASSERT_TRUE(decode_odrive_set_axis_state(poisoned(frame(0x067, {0x08, 0x00, 0x00, 0x00})), state));
  EXPECT_EQ(state, odrive_axis_state::kClosedLoop);
  EXPECT_FALSE(decode_odrive_set_axis_state(frame(0x067, {0x08, 0x00, 0x00}), state));
  double torque = 0.0;
  ASSERT_TRUE(decode_odrive_set_input_torque(poisoned(frame(0x06E, {0x00, 0x00, 0xC0, 0x3F})), torque));
  EXPECT_EQ(torque, 1.5);
  EXPECT_FALSE(decode_odrive_set_input_torque(frame(0x06E, {0x00, 0x00, 0xC0}), torque));
  std::uint32_t control = 0, input = 0;
  CanFrame mode = encode_odrive_set_controller_mode(kNode, 1, 1);
  mode.len = 7;
  EXPECT_FALSE(decode_odrive_set_controller_mode(mode, control, input));
}

TEST(OdriveCodec, RefusesFdExtendedAndErrorFrames) {
  const CanFrame good = encode_odrive_encoder_estimates(kNode, {1.0, 2.0});
  CanFrame fd = good;
  fd.fd = true;
  CanFrame ext = good;
  ext.extended = true;
  CanFrame err = good;
  err.error = true;
  CanFrame wide = good;  // not an 11-bit id, even without the extended flag
  wide.id |= 0x800U;
  OdriveEncoderEstimates e;
  std::uint8_t node = 0, cmd = 0;
  for (const CanFrame& f : {fd, ext, err, wide}) EXPECT_FALSE(decode_odrive_encoder_estimates(f, e));
  EXPECT_TRUE(odrive_split_id(fd, node, cmd)) << "an 11-bit FD frame still has an ODrive-shaped id";
  for (const CanFrame& f : {ext, err, wide}) EXPECT_FALSE(odrive_split_id(f, node, cmd));

  std::uint32_t state = 0;
  CanFrame st = encode_odrive_set_axis_state(kNode, 8);
  st.fd = true;
  EXPECT_FALSE(decode_odrive_set_axis_state(st, state));
  st.fd = false;
  st.extended = true;
  EXPECT_FALSE(decode_odrive_set_axis_state(st, state));
  st.extended = false;
  st.error = true;
  EXPECT_FALSE(decode_odrive_set_axis_state(st, state));
  OdriveHeartbeat h;
  CanFrame hb = encode_odrive_heartbeat(kNode, {});
  hb.fd = true;
  EXPECT_FALSE(decode_odrive_heartbeat(hb, h));
}

TEST(OdriveCodec, RefusesNonFiniteFloats) {
  const std::vector<std::uint8_t> nan{0x00, 0x00, 0xC0, 0x7F};
  const std::vector<std::uint8_t> inf{0x00, 0x00, 0x80, 0xFF};
  OdriveEncoderEstimates e{7.0, 7.0};
  EXPECT_FALSE(
      decode_odrive_encoder_estimates(frame(0x069, {0, 0, 0, 0, nan[0], nan[1], nan[2], nan[3]}), e));
  EXPECT_FALSE(
      decode_odrive_encoder_estimates(frame(0x069, {inf[0], inf[1], inf[2], inf[3], 0, 0, 0, 0}), e));
  EXPECT_EQ(e.pos_rev, 7.0) << "a refused frame leaves the output alone";
  EXPECT_EQ(e.vel_rev_s, 7.0);
  OdriveTorques t{7.0, 7.0};
  EXPECT_FALSE(decode_odrive_torques(frame(0x07C, {0, 0, 0, 0, inf[0], inf[1], inf[2], inf[3]}), t));
  EXPECT_EQ(t.target_Nm, 7.0);
  double torque = 7.0;
  EXPECT_FALSE(
      decode_odrive_set_input_torque(frame(0x06E, {nan[0], nan[1], nan[2], nan[3], 0, 0, 0, 0}), torque));
  EXPECT_EQ(torque, 7.0);
}

TEST(OdriveCodec, ReadsNothingPastLen) {
  // 8 bytes of zeros, then poison: a reader past len would see a NaN or a different value.
  for (const std::uint8_t poison : {std::uint8_t{0x00}, std::uint8_t{0xFF}, std::uint8_t{0x7F}}) {
    OdriveHeartbeat h;
    ASSERT_TRUE(decode_odrive_heartbeat(poisoned(encode_odrive_heartbeat(kNode, {}), poison), h));
    EXPECT_EQ(h.axis_error, 0U);
    EXPECT_FALSE(h.trajectory_done);
    OdriveEncoderEstimates e;
    ASSERT_TRUE(
        decode_odrive_encoder_estimates(poisoned(encode_odrive_encoder_estimates(kNode, {}), poison), e));
    EXPECT_EQ(e.pos_rev, 0.0);
    EXPECT_EQ(e.vel_rev_s, 0.0);
    OdriveTorques t;
    ASSERT_TRUE(decode_odrive_torques(poisoned(encode_odrive_torques(kNode, {}), poison), t));
    EXPECT_EQ(t.estimate_Nm, 0.0);
    std::uint32_t control = 1, input = 1;
    ASSERT_TRUE(decode_odrive_set_controller_mode(
        poisoned(encode_odrive_set_controller_mode(kNode, 0, 0), poison), control, input));
    EXPECT_EQ(input, 0U);
  }
}

TEST(OdriveCodec, SplitIdGivesNodeAndCommand) {
  std::uint8_t node = 0, cmd = 0;
  ASSERT_TRUE(odrive_split_id(frame(0x07C, {}), node, cmd));
  EXPECT_EQ(node, 3);
  EXPECT_EQ(cmd, odrive_cmd::kTorques);
  ASSERT_TRUE(odrive_split_id(frame(0x7FF, {}), node, cmd));
  EXPECT_EQ(node, 0x3F);
  EXPECT_EQ(cmd, 0x1F);
}

}  // namespace
}  // namespace tandem::drivers
