// tandem-canbus dump --vehicle: each protocol's frames named by node and decoded.
#include "drivers/can/frame_names.hpp"

#include <gtest/gtest.h>

#include "drivers/motor/mit_codec.hpp"
#include "drivers/motor/moteus_codec.hpp"
#include "drivers/motor/odrive_codec.hpp"

namespace tandem::drivers {
namespace {

NodeConfig qdd_node(const char* name, QddProtocol p, std::uint8_t id) {
  NodeConfig n;
  n.name = name;
  n.kind = NodeKind::kQdd;
  n.qdd.protocol = p;
  n.qdd.id = id;
  n.node_id = id;
  return n;
}

TEST(FrameNames, NamesEachProtocolsFrames) {
  BusLayout l;
  l.nodes = {qdd_node("j1", QddProtocol::kMit, 1), qdd_node("j2", QddProtocol::kMoteus, 2),
             qdd_node("j3", QddProtocol::kOdrive, 3)};
  BusConfig b;
  b.name = "arm";
  b.fd = true;
  b.nodes = {"j1", "j2", "j3"};
  l.buses = {b};
  const auto say = [&](const CanFrame& f) { return describe_frame(l, l.buses[0], f); };

  EXPECT_EQ(say(encode_mit_special(1, MitSpecial::kEnterMotorMode)), "j1 mit enter-motor-mode");
  MitCommand c;
  c.t_Nm = 1.5;
  EXPECT_EQ(say(encode_mit_command(1, MitRanges{}, c)).rfind("j1 mit command", 0), 0U);
  MitReply r;
  r.drive_id = 1;
  r.len = 8;
  r.error = 2;
  EXPECT_NE(say(encode_mit_reply(0, MitRanges{}, r)).find("j1 mit reply"), std::string::npos);
  EXPECT_NE(say(encode_mit_reply(0, MitRanges{}, r)).find("error=2"), std::string::npos);

  MoteusCommand m;
  m.run = true;
  m.ff_torque_Nm = 1.5;
  const std::string cmd = say(encode_moteus_command(0, 2, m));
  EXPECT_NE(cmd.find("j2 moteus command from 0 mode=10 torque=1.500 N m"), std::string::npos) << cmd;
  MoteusState s;
  s.has = MoteusState::kHasMode | MoteusState::kHasFault;
  s.mode = moteus_mode::kTimeout;
  EXPECT_EQ(say(encode_moteus_reply(2, 0, s)), "j2 moteus reply mode=11 fault=0");

  EXPECT_EQ(say(encode_odrive_set_input_torque(3, 1.5)), "j3 odrive set_input_torque 1.500 N m");
  OdriveHeartbeat h;
  h.axis_state = odrive_axis_state::kIdle;
  h.axis_error = odrive_error::kWatchdogTimerExpired;
  EXPECT_EQ(say(encode_odrive_heartbeat(3, h)), "j3 odrive heartbeat axis_state=1 axis_error=0x01000000");
  EXPECT_EQ(say(encode_odrive_encoder_estimates(3, {2.5, -1.25})),
            "j3 odrive encoder pos=2.50000 rev vel=-1.2500 rev/s");

  CanFrame sync;
  sync.id = 0x080;
  EXPECT_EQ(say(sync), "SYNC");
  CanFrame other;
  other.id = 0x123;
  other.len = 2;
  EXPECT_EQ(say(other), "") << "no node of the bus uses 0x123";
}

}  // namespace
}  // namespace tandem::drivers
