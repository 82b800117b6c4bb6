// PDO codec, unit conversions, and a controller-side drive against the
// simulated drive over the simulated bus (NMT, SYNC, PDOs, EMCY, SDO).
#include <cmath>
#include <numbers>

#include "drivers/motor/cst_drive.hpp"
#include "drivers/motor/sdo_client.hpp"
#include "drivers/motor/sim_drive.hpp"
#include "tests/drivers/sim_bus_fixture.hpp"

namespace tandem::drivers {
namespace {

std::vector<int> bytes(const CanFrame& f) {
  return {f.data.begin(), f.data.begin() + f.len};
}

TEST(Pdo, CstRpdoBytesByHand) {
  const Cia402NodeConfig c = default_cst_drive_config(1, true);
  PdoValues v;
  v[PdoObject::kControlword] = 0x000F;
  v[PdoObject::kTargetTorque] = -250;  // 0xFF06
  const CanFrame f = encode_pdo(c.rpdo, v);
  EXPECT_EQ(f.id, 0x201U);
  EXPECT_EQ(bytes(f), (std::vector<int>{0x0F, 0x00, 0x06, 0xFF}));
}

TEST(Pdo, TpdoRoundTripAndSignExtension) {
  const Cia402NodeConfig c = default_cst_drive_config(3, true);
  PdoValues v;
  v[PdoObject::kStatusword] = 0x0237;
  v[PdoObject::kPositionActual] = -123456;
  v[PdoObject::kVelocityActual] = 2'000'000;
  v[PdoObject::kTorqueActual] = -32768;
  const CanFrame a = encode_pdo(c.tpdo[0], v);
  const CanFrame b = encode_pdo(c.tpdo[1], v);
  EXPECT_EQ(a.id, 0x183U);
  EXPECT_EQ(b.id, 0x283U);
  // statusword 37 02, position -123456 = 0xFFFE1DC0 -> C0 1D FE FF
  EXPECT_EQ(bytes(a), (std::vector<int>{0x37, 0x02, 0xC0, 0x1D, 0xFE, 0xFF}));
  PdoValues back;
  ASSERT_TRUE(decode_pdo(c.tpdo[0], a, back));
  ASSERT_TRUE(decode_pdo(c.tpdo[1], b, back));
  EXPECT_EQ(back[PdoObject::kPositionActual], -123456);
  EXPECT_EQ(back[PdoObject::kVelocityActual], 2'000'000);
  EXPECT_EQ(back[PdoObject::kTorqueActual], -32768);
  EXPECT_FALSE(decode_pdo(c.tpdo[0], b, back)) << "wrong COB-ID";
}

TEST(Pdo, OutOfRangeTargetSaturates) {
  const Cia402NodeConfig c = default_cst_drive_config(1, false);
  PdoValues v;
  v[PdoObject::kTargetTorque] = 100000;
  PdoValues back;
  ASSERT_TRUE(decode_pdo(c.rpdo, encode_pdo(c.rpdo, v), back));
  EXPECT_EQ(back[PdoObject::kTargetTorque], 32767);
}

TEST(DriveScaling, ConversionsInJointUnits) {
  DriveScaling s;
  s.counts_per_rev = 4096;
  s.gear_ratio = 100;
  s.rated_torque_Nm = 0.5;
  s.torque_constant_Nm_A = 0.05;
  // One joint revolution = 100 motor revolutions = 409600 counts.
  EXPECT_NEAR(joint_position_rad(s, 409600), 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(joint_velocity_rad_s(s, -204800), -std::numbers::pi, 1e-12);
  // 25 N m at the joint = 0.25 N m at the motor = 500 per mille of 0.5 N m.
  EXPECT_EQ(target_torque_permille(s, 25.0), 500);
  EXPECT_NEAR(joint_torque_Nm(s, 500), 25.0, 1e-12);
  EXPECT_NEAR(motor_current_A(s, 25.0), 5.0, 1e-12);
  EXPECT_EQ(target_torque_permille(s, 1e9), 32767);
  EXPECT_EQ(target_torque_permille(s, std::nan("")), 0);
  EXPECT_EQ(position_counts(s, 2 * std::numbers::pi), 409600);
}

using testing::drain;
using testing::send_one;
using testing::SimBusTest;

// Controller and drive on one lock-step bus, 1 ms cycles.
class DriveOverSimBus : public SimBusTest {
 protected:
  void SetUp() override {
    SimBusTest::SetUp();
    ctl_port_ = bus_->attach("controller");
    drv_port_ = bus_->attach("drive");
    scaling_.gear_ratio = 50;
    scaling_.rated_torque_Nm = 1.0;
    node_cfg_ = default_cst_drive_config(2, true);
  }
  // The drive's side of one bus step: answer every frame it received.
  void run_drive(SimulatedCia402Node& dev) {
    for (const CanFrame& f : drain(*drv_port_)) {
      CanFrame out[4];
      const std::size_t n = dev.on_frame(f, out);
      for (std::size_t i = 0; i < n; ++i) send_one(*drv_port_, out[i]);
    }
  }
  // One controller cycle: SYNC, let the drive answer, read feedback, send the command.
  void cycle(CstDrive& drive, SimulatedCia402Node& dev, double tau_Nm) {
    drive.node().begin_cycle();
    send_one(*ctl_port_, encode_sync());
    t_ += 300'000;
    bus_->set_time_ns(t_);
    run_drive(dev);
    t_ += 300'000;
    bus_->set_time_ns(t_);
    for (const CanFrame& f : drain(*ctl_port_)) (void)drive.node().on_frame(f, t_);
    send_one(*ctl_port_, drive.command(tau_Nm));
    t_ += 400'000;
    bus_->set_time_ns(t_);
    run_drive(dev);
  }
  std::unique_ptr<SimBusPort> ctl_port_, drv_port_;
  DriveScaling scaling_;
  Cia402NodeConfig node_cfg_;
  std::int64_t t_ = 0;
};

TEST_F(DriveOverSimBus, StartEnableCommandFaultAndReset) {
  CstDrive drive(node_cfg_, scaling_);
  SimulatedCia402Node dev(node_cfg_);
  dev.feedback()[PdoObject::kPositionActual] = position_counts(scaling_, 0.5);
  dev.feedback()[PdoObject::kVelocityActual] = velocity_counts_s(scaling_, -0.25);

  // Pre-operational: SYNC gets no TPDO.
  cycle(drive, dev, 0.0);
  EXPECT_FALSE(drive.node().feedback_complete());
  send_one(*ctl_port_, encode_nmt(NmtCommand::kStart, 2));
  drive.node().master().set_enabled(true);
  for (int i = 0; i < 6; ++i) cycle(drive, dev, 20.0);
  EXPECT_TRUE(drive.node().feedback_complete());
  EXPECT_EQ(dev.nmt_state(), NmtState::kOperational);
  EXPECT_EQ(dev.device().state(), Cia402State::kOperationEnabled);
  EXPECT_EQ(drive.node().state(), Cia402State::kOperationEnabled);
  // 20 N m joint / 50 gear / 1 N m rated = 400 per mille.
  EXPECT_EQ(dev.targets()[PdoObject::kTargetTorque], 400);
  EXPECT_NEAR(drive.feedback().q_rad, 0.5, 2 * std::numbers::pi / 4096 / 50);
  EXPECT_NEAR(drive.feedback().dq_rad_s, -0.25, 2 * std::numbers::pi / 4096 / 50);

  // Drive fault: EMCY reaches the controller, the state machine stays in fault.
  send_one(*drv_port_, dev.raise_fault(0x2310));
  for (int i = 0; i < 5; ++i) cycle(drive, dev, 20.0);
  EXPECT_EQ(drive.node().emcy_count(), 1U);
  EXPECT_EQ(drive.node().last_emcy().error_code, 0x2310);
  EXPECT_EQ(drive.node().state(), Cia402State::kFault);
  EXPECT_FALSE(dev.device().torque_enabled());
  drive.node().master().request_fault_reset();
  for (int i = 0; i < 6; ++i) cycle(drive, dev, 20.0);
  EXPECT_EQ(drive.node().state(), Cia402State::kOperationEnabled);
}

// Issue 16: a drive that leaves operation-enabled on its own without a fault
// (its quick stop, STO) was not a fault: the master walked it back up and
// the law's torque came back. Now the node latches it, and a disable by the
// master itself is not one.
TEST_F(DriveOverSimBus, QuickStopOrStoIsADropOut) {
  const auto enabled_pair = [&](CstDrive& drive, SimulatedCia402Node& dev) {
    send_one(*ctl_port_, encode_nmt(NmtCommand::kStart, 2));
    drive.node().master().set_enabled(true);
    for (int i = 0; i < 6; ++i) cycle(drive, dev, 5.0);
    ASSERT_EQ(drive.node().state(), Cia402State::kOperationEnabled);
    ASSERT_FALSE(drive.node().dropped_out()) << "walking up is not a drop-out";
  };
  {
    SCOPED_TRACE("quick stop");
    CstDrive drive(node_cfg_, scaling_);
    SimulatedCia402Node dev(node_cfg_);
    enabled_pair(drive, dev);
    dev.device().quick_stop();
    cycle(drive, dev, 5.0);
    EXPECT_EQ(drive.node().state(), Cia402State::kQuickStopActive);
    EXPECT_TRUE(drive.node().dropped_out());
    for (int i = 0; i < 6; ++i) cycle(drive, dev, 5.0);  // the master walks it up again ...
    EXPECT_TRUE(drive.node().dropped_out()) << "... but the drop-out stays latched";
  }
  {
    SCOPED_TRACE("STO");
    CstDrive drive(node_cfg_, scaling_);
    SimulatedCia402Node dev(node_cfg_);
    enabled_pair(drive, dev);
    dev.device().safe_torque_off();
    cycle(drive, dev, 5.0);
    EXPECT_EQ(drive.node().state(), Cia402State::kSwitchOnDisabled);
    EXPECT_TRUE(drive.node().dropped_out());
  }
  {
    SCOPED_TRACE("a fault is reported as a fault, not as a drop-out");
    CstDrive drive(node_cfg_, scaling_);
    SimulatedCia402Node dev(node_cfg_);
    enabled_pair(drive, dev);
    send_one(*drv_port_, dev.raise_fault(0x2310));
    for (int i = 0; i < 3; ++i) cycle(drive, dev, 5.0);
    EXPECT_EQ(drive.node().state(), Cia402State::kFault);
    EXPECT_FALSE(drive.node().dropped_out());
  }
  {
    SCOPED_TRACE("the master's own disable");
    CstDrive drive(node_cfg_, scaling_);
    SimulatedCia402Node dev(node_cfg_);
    enabled_pair(drive, dev);
    drive.node().master().set_enabled(false);
    for (int i = 0; i < 4; ++i) cycle(drive, dev, 0.0);
    EXPECT_FALSE(applies_torque(drive.node().state())) << to_string(drive.node().state());
    EXPECT_FALSE(drive.node().dropped_out());
  }
}

TEST_F(DriveOverSimBus, SilencedDriveIsNoticedByTheController) {
  node_cfg_.heartbeat_timeout_ns = 30'000'000;
  CstDrive drive(node_cfg_, scaling_);
  SimulatedCia402Node dev(node_cfg_);
  send_one(*ctl_port_, encode_nmt(NmtCommand::kStart, 2));
  drive.node().start_heartbeat_watch(t_);
  for (int i = 0; i < 5; ++i) {
    cycle(drive, dev, 0.0);
    send_one(*drv_port_, dev.heartbeat());
  }
  EXPECT_TRUE(drive.node().feedback_complete());
  EXPECT_FALSE(drive.node().heartbeat_expired(t_));
  FaultSpec f;
  f.kind = FaultKind::kSilence;
  f.node = drv_port_->slot();
  ASSERT_GE(bus_->inject(f), 0);
  int stale_cycles = 0;
  for (int i = 0; i < 40; ++i) {
    cycle(drive, dev, 0.0);
    send_one(*drv_port_, dev.heartbeat());
    stale_cycles += drive.node().feedback_complete() ? 0 : 1;
  }
  EXPECT_EQ(stale_cycles, 40) << "no TPDO reaches the controller";
  EXPECT_TRUE(drive.node().heartbeat_expired(t_)) << "40 ms without heartbeat, consumer time 30 ms";
  EXPECT_GT(bus_->stats().nodes[static_cast<std::size_t>(drv_port_->slot())].dropped, 40U);
}

TEST_F(DriveOverSimBus, HeartbeatConsumerExpires) {
  node_cfg_.heartbeat_timeout_ns = 50'000'000;
  Cia402Node node(node_cfg_);
  SimulatedCia402Node dev(node_cfg_);
  node.start_heartbeat_watch(0);
  for (int ms = 0; ms < 100; ++ms) {
    if (ms % 20 == 0 && ms < 60) send_one(*drv_port_, dev.heartbeat());  // stops after 40 ms
    t_ += 1'000'000;
    bus_->set_time_ns(t_);
    for (const CanFrame& f : drain(*ctl_port_)) (void)node.on_frame(f, t_);
    if (ms < 85) {
      EXPECT_FALSE(node.heartbeat_expired(t_)) << "at " << ms << " ms";
    }
  }
  EXPECT_TRUE(node.heartbeat_expired(t_)) << "last heartbeat at ~40 ms, timeout 50 ms";
  EXPECT_EQ(node.nmt_state(), NmtState::kPreOperational);
}

// Issue 16: an EMCY and its reset (error code 0) in one cycle left only the
// reset as the last EMCY, and the fault was missed. The error is latched.
TEST_F(DriveOverSimBus, AnEmcyResetInTheSameCycleDoesNotHideTheError) {
  Cia402Node node(node_cfg_);
  send_one(*drv_port_, encode_emcy(2, Emcy{0x2310, 0x01, {}}));
  send_one(*drv_port_, encode_emcy(2, Emcy{0x0000, 0x00, {}}));
  t_ += 1'000'000;
  bus_->set_time_ns(t_);
  for (const CanFrame& f : drain(*ctl_port_)) (void)node.on_frame(f, t_);
  EXPECT_EQ(node.emcy_count(), 2U);
  EXPECT_EQ(node.last_emcy().error_code, 0) << "the reset came last";
  EXPECT_TRUE(node.emcy_error_seen());
  Cia402Node other(node_cfg_);
  send_one(*drv_port_, encode_emcy(2, Emcy{0x0000, 0x00, {}}));
  t_ += 1'000'000;
  bus_->set_time_ns(t_);
  for (const CanFrame& f : drain(*ctl_port_)) (void)other.on_frame(f, t_);
  EXPECT_FALSE(other.emcy_error_seen()) << "a reset alone is no error";
}

// Issue 16: the heartbeat and feedback times are what the caller passes
// (CanRobotBus passes the frame's stamp), and never go back: a frame that
// queued keeps its age.
TEST_F(DriveOverSimBus, FeedbackAndHeartbeatTimesAreTheFramesNotTheDrains) {
  node_cfg_.heartbeat_timeout_ns = 50'000'000;
  CstDrive drive(node_cfg_, scaling_);
  SimulatedCia402Node dev(node_cfg_);
  send_one(*ctl_port_, encode_nmt(NmtCommand::kStart, 2));
  drive.node().start_heartbeat_watch(t_);
  for (int i = 0; i < 3; ++i) cycle(drive, dev, 0.0);
  send_one(*drv_port_, dev.heartbeat());
  t_ += 1'000'000;
  bus_->set_time_ns(t_);
  const std::vector<CanFrame> queued = drain(*ctl_port_);
  ASSERT_FALSE(queued.empty());
  const std::int64_t sent_ns = queued.back().stamp_ns;
  // Processed 60 ms later with the frame's own stamp: 60 ms old.
  for (const CanFrame& f : queued) (void)drive.node().on_frame(f, f.stamp_ns);
  EXPECT_TRUE(drive.node().heartbeat_expired(sent_ns + 60'000'000)) << "its stamp, not the drain, is its age";
  EXPECT_FALSE(drive.node().heartbeat_expired(sent_ns + 40'000'000));
  const std::int64_t fb = drive.node().last_feedback_ns();
  EXPECT_GT(fb, 0);
  EXPECT_LE(fb, t_);
  // An older stamp arriving later does not make the node younger or older.
  CanFrame old = queued.back();
  old.stamp_ns = sent_ns - 10'000'000;
  (void)drive.node().on_frame(old, old.stamp_ns);
  EXPECT_TRUE(drive.node().heartbeat_expired(sent_ns + 60'000'000));
  EXPECT_FALSE(drive.node().heartbeat_expired(sent_ns + 45'000'000)) << "the older frame did not age it";
}

TEST_F(DriveOverSimBus, SdoReadWriteAndAbort) {
  SimulatedCia402Node dev(node_cfg_);
  auto transfer = [&](const SdoRequest& rq) {
    send_one(*ctl_port_, encode_sdo_request(2, rq));
    t_ += 500'000;
    bus_->set_time_ns(t_);
    run_drive(dev);
    t_ += 500'000;
    bus_->set_time_ns(t_);
    SdoResponse rsp;
    auto got = drain(*ctl_port_);
    EXPECT_EQ(got.size(), 1U);
    EXPECT_TRUE(!got.empty() && decode_sdo_response(got[0], 2, rsp));
    return rsp;
  };
  SdoResponse r = transfer({true, 0x6060, 0, static_cast<std::uint32_t>(kModeCyclicSyncTorque), 1});
  EXPECT_TRUE(r.write_ack);
  r = transfer({false, 0x6061, 0, 0, 0});
  EXPECT_FALSE(r.abort);
  EXPECT_EQ(r.value, 10U) << "mode display follows the CST mode";
  r = transfer({true, 0x1000, 0, 1, 4});
  EXPECT_TRUE(r.abort);
  EXPECT_EQ(r.value, kSdoAbortReadOnly);
  r = transfer({false, 0x2FFF, 1, 0, 0});
  EXPECT_TRUE(r.abort);
  EXPECT_EQ(r.value, kSdoAbortNoObject);
}

TEST_F(DriveOverSimBus, SdoClientConfiguresTheDriveAtStartUp) {
  SimulatedCia402Node dev(node_cfg_);
  SdoTiming timing;
  timing.idle = [&] {  // the bus and the drive move on while the client waits
    t_ += 100'000;
    bus_->set_time_ns(t_);
    run_drive(dev);
  };
  sdo_write(*ctl_port_, 2, 0x6060, 0, static_cast<std::uint32_t>(kModeCyclicSyncTorque), 1, timing);
  EXPECT_EQ(sdo_read(*ctl_port_, 2, 0x6061, 0, timing), 10U);
  sdo_write(*ctl_port_, 2, 0x1017, 0, 50, 2, timing);
  EXPECT_EQ(dev.object(0x1017, 0)->value, 50U);
  try {
    sdo_write(*ctl_port_, 2, 0x1000, 0, 1, 4, timing);
    FAIL() << "read-only object written";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "SDO node 2 object 0x1000:00: aborted by the node, code 0x06010002");
  }
  try {
    (void)sdo_read(*ctl_port_, 9, 0x6041, 0, {20'000'000, timing.idle});  // no node 9 on the bus
    FAIL() << "answer from a missing node";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "SDO node 9 object 0x6041:00: no response within 20 ms");
  }
}

// Found by fuzz_base_drive (issue 16): a wrench beyond int64 counts (or +inf
// from a huge finite value) went through llround to LLONG_MIN and was sent
// as full force the other way. Now it saturates on its own side.
TEST(BaseDrive, AHugeWrenchSaturatesOnItsOwnSide) {
  BaseDrive base(default_base_drive_config(10));
  const CanFrame cmd = base.command({1e18, -1e18, 1e308});
  const auto i16 = [&](std::size_t at) {
    return static_cast<std::int16_t>(cmd.data[at] | (cmd.data[at + 1] << 8));
  };
  EXPECT_EQ(i16(2), 32767) << "force x";
  EXPECT_EQ(i16(4), -32768) << "force y";
  EXPECT_EQ(i16(6), 32767) << "moment z";
}

TEST(BaseDrive, WrenchAndOdometryUnits) {
  const Cia402NodeConfig c = default_base_drive_config(10);
  BaseDrive base(c);
  const CanFrame cmd = base.command({12.3, -4.5, 0.67});
  EXPECT_EQ(cmd.id, 0x20AU);
  ASSERT_EQ(cmd.len, 8);
  // controlword 06 00 (shutdown: state unknown yet), Fx 123 = 7B 00, Fy -45 = D3 FF, Mz 67 = 43 00
  EXPECT_EQ(bytes(cmd), (std::vector<int>{0x06, 0x00, 0x7B, 0x00, 0xD3, 0xFF, 0x43, 0x00}));
  PdoValues v;
  v[PdoObject::kBaseX] = 12345;   // 1.2345 m
  v[PdoObject::kBaseY] = -20000;  // -2 m
  v[PdoObject::kBaseTheta] = 1'570'796;
  v[PdoObject::kStatusword] = 0x0237;
  v[PdoObject::kBaseVx] = 2500;  // 0.1 mm/s
  v[PdoObject::kBaseVy] = -1000;
  v[PdoObject::kBaseWz] = 3000;  // 0.1 mrad/s
  for (std::uint8_t i = 0; i < c.tpdo_count; ++i)
    ASSERT_TRUE(base.node().on_frame(encode_pdo(c.tpdo[i], v), 0));
  const PlanarOdometry o = base.odometry();
  EXPECT_NEAR(o.x_m, 1.2345, 1e-12);
  EXPECT_NEAR(o.y_m, -2.0, 1e-12);
  EXPECT_NEAR(o.theta_rad, 1.570796, 1e-12);
  EXPECT_NEAR(o.vx_m_s, 0.25, 1e-12);
  EXPECT_NEAR(o.vy_m_s, -0.1, 1e-12);
  EXPECT_NEAR(o.wz_rad_s, 0.3, 1e-12);
  EXPECT_EQ(base.node().state(), Cia402State::kOperationEnabled);
  EXPECT_TRUE(base.node().feedback_complete());
}

}  // namespace
}  // namespace tandem::drivers

namespace tandem::drivers {
namespace {

/// 0x6007 written over SDO, as tandem-rt's start-up does.
void set_abort_option(SimulatedCia402Node& node, std::uint8_t id, std::uint32_t option) {
  SdoRequest w;
  w.write = true;
  w.index = 0x6007;
  w.value = option;
  w.size = 2;
  CanFrame out[4];
  ASSERT_EQ(node.on_frame(encode_sdo_request(id, w), out), 1U);
  ASSERT_EQ(node.object(0x6007, 0)->value, option);
}

/// NMT operational, 0x6007 = `option`, walked to operation-enabled.
SimulatedCia402Node enabled_node(const Cia402NodeConfig& c, std::uint32_t option) {
  SimulatedCia402Node node(c);
  CanFrame out[4];
  set_abort_option(node, c.node_id, option);
  (void)node.on_frame(encode_nmt(NmtCommand::kStart, 0), out);
  for (const std::uint16_t cw :
       {controlword::kShutdown, controlword::kSwitchOn, controlword::kEnableOperation})
    node.device().apply_controlword(cw);
  return node;
}

// Issue 16: a controller that dies without a word (SIGKILL) left every drive
// enabled with its last torque. The simulated drive's own watchdog: enabled
// and no SYNC for sync_timeout_ns = the abort-connection reaction (fault).
TEST(SimulatedDrive, SyncLossTakesTheAbortConnectionReaction) {
  Cia402NodeConfig c = default_cst_drive_config(3, false);
  c.sync_timeout_ns = 200'000'000;
  SimulatedCia402Node node = enabled_node(c, 1);  // 1: fault, as tandem-rt configures it
  ASSERT_TRUE(node.device().torque_enabled());
  const CanFrame sync = encode_sync(kSyncCobId);
  CanFrame out[4];
  CanFrame emcy;
  constexpr std::int64_t kMs = 1'000'000;
  for (std::int64_t t = 0; t <= 100 * kMs; t += kMs) {  // SYNC every period: never fires
    (void)node.on_frame(sync, out);
    ASSERT_FALSE(node.sync_watchdog(t, emcy)) << t;
  }
  // Silence: 200 ms after the last SYNC is still within the timeout.
  for (std::int64_t t = 101 * kMs; t <= 300 * kMs; t += kMs) ASSERT_FALSE(node.sync_watchdog(t, emcy)) << t;
  EXPECT_TRUE(node.device().torque_enabled());
  ASSERT_TRUE(node.sync_watchdog(301 * kMs, emcy));
  EXPECT_FALSE(node.device().torque_enabled()) << "the fault reaction: torque off";
  Emcy e;
  ASSERT_TRUE(decode_emcy(emcy, 3, e));
  EXPECT_EQ(e.error_code, SimulatedCia402Node::kEmcySyncLost);
  EXPECT_FALSE(node.sync_watchdog(400 * kMs, emcy)) << "fires once";
  // As shipped (0x6007 = 0: no reaction): the torque stays on. Why
  // tandem-rt writes 0x6007 at start-up (CanRobotBus::start).
  SimulatedCia402Node shipped(c);
  EXPECT_EQ(shipped.object(0x6007, 0)->value, 0U);
  (void)shipped.on_frame(encode_nmt(NmtCommand::kStart, 0), out);
  for (const std::uint16_t cw :
       {controlword::kShutdown, controlword::kSwitchOn, controlword::kEnableOperation})
    shipped.device().apply_controlword(cw);
  EXPECT_FALSE(shipped.sync_watchdog(0, emcy));
  EXPECT_FALSE(shipped.sync_watchdog(10'000 * kMs, emcy));
  EXPECT_TRUE(shipped.device().torque_enabled());
  // Off (sync_timeout 0): a disabled watchdog never fires.
  c.sync_timeout_ns = 0;
  SimulatedCia402Node off = enabled_node(c, 1);
  EXPECT_FALSE(off.sync_watchdog(0, emcy));
  EXPECT_FALSE(off.sync_watchdog(10'000 * kMs, emcy));
  EXPECT_TRUE(off.device().torque_enabled());
}

// The safe stop's last resort: an NMT stop (or pre-operational) to an
// enabled drive ends its PDOs, a communication error answered by its
// abort-connection option 0x6007: 1 = fault, 2 = disable voltage, 0 = none.
TEST(SimulatedDrive, NmtStopWhileEnabledTakesTheAbortConnectionReaction) {
  const Cia402NodeConfig c = default_cst_drive_config(3, false);
  CanFrame out[4];
  SimulatedCia402Node fault = enabled_node(c, 1);
  ASSERT_TRUE(fault.device().torque_enabled());
  (void)fault.on_frame(encode_nmt(NmtCommand::kStop, 0), out);
  EXPECT_EQ(fault.nmt_state(), NmtState::kStopped);
  EXPECT_EQ(fault.device().state(), Cia402State::kFaultReactionActive);
  EXPECT_FALSE(fault.device().torque_enabled());

  SimulatedCia402Node preop = enabled_node(c, 1);
  (void)preop.on_frame(encode_nmt(NmtCommand::kEnterPreOperational, 3), out);
  EXPECT_FALSE(preop.device().torque_enabled());

  for (const std::uint32_t option : {2U, 0U}) {
    SimulatedCia402Node n = enabled_node(c, option);
    (void)n.on_frame(encode_nmt(NmtCommand::kStop, 0), out);
    if (option == 2U)
      EXPECT_EQ(n.device().state(), Cia402State::kSwitchOnDisabled);
    else
      EXPECT_TRUE(n.device().torque_enabled()) << "0x6007 = 0: no reaction (why tandem sets it)";
  }
}

// A drive whose CiA 402 layer ignores disabling controlwords (the safe
// stop's timeout case) still obeys NMT.
TEST(SimulatedDrive, IgnoreDisableKeepsTheTorqueUntilNmtStop) {
  const Cia402NodeConfig c = default_cst_drive_config(3, false);
  SimulatedCia402Node n = enabled_node(c, 1);
  n.set_ignore_disable(true);
  PdoValues t;
  CanFrame out[4];
  for (const std::uint16_t cw :
       {controlword::kSwitchOn, controlword::kShutdown, controlword::kDisableVoltage}) {
    t[PdoObject::kControlword] = cw;
    (void)n.on_frame(encode_pdo(c.rpdo, t), out);
    EXPECT_TRUE(n.device().torque_enabled()) << "controlword 0x" << std::hex << cw;
  }
  (void)n.on_frame(encode_nmt(NmtCommand::kStop, 0), out);
  EXPECT_FALSE(n.device().torque_enabled());
}

}  // namespace
}  // namespace tandem::drivers
