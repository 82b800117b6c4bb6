// The controller side of each QDD protocol (QddDrive) against its simulated
// drive end (SimulatedQddDrive), frame by frame through the real codecs:
// enable, torque within the drive's limit, disable confirmed, the fault and
// drop-out mapping, the controller's view of a silent drive, and the
// drive's own watchdog when the controller falls silent.
#include "drivers/motor/qdd_drive.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "drivers/motor/moteus_codec.hpp"
#include "drivers/motor/odrive_codec.hpp"
#include "drivers/motor/sim_qdd_drive.hpp"

namespace tandem::drivers {
namespace {

constexpr std::int64_t kPeriod_ns = 1'000'000;

QddConfig config_of(QddProtocol p) {
  QddConfig c;
  c.protocol = p;
  c.id = 3;
  c.host_id = 0;
  c.gear_ratio = 2.0;
  c.torque_limit_Nm = 16.0;
  c.watchdog_s = 0.1;
  c.mit.t_max_Nm = 18.0;
  return c;
}

/// One controller and one drive on an ideal wire, cycle by cycle.
struct Pair {
  explicit Pair(QddProtocol p) : cfg(config_of(p)), ctl(cfg), drive(cfg) {}
  QddConfig cfg;
  QddDrive ctl;
  SimulatedQddDrive drive;
  std::int64_t now_ns = 0;
  bool drive_answers = true;
  bool controller_sends = true;

  /// One cycle: the controller's frames to the drive, the drive's answer back.
  void cycle(double tau_joint_Nm, double q_rad = 0.3, double dq_rad_s = -0.2) {
    now_ns += kPeriod_ns;
    ctl.begin_cycle();
    if (controller_sends) {
      std::array<CanFrame, kQddMaxFramesPerCycle> out{};
      const std::size_t n = ctl.command(tau_joint_Nm, out);
      for (std::size_t i = 0; i < n; ++i) EXPECT_TRUE(drive.on_frame(out[i], now_ns));
    }
    drive.set_state(q_rad, dq_rad_s);
    (void)drive.watchdog(now_ns);
    std::array<CanFrame, 8> back{};
    const std::size_t k = drive.answer(now_ns, back);
    if (drive_answers) {
      for (std::size_t i = 0; i < k; ++i) EXPECT_TRUE(ctl.on_frame(back[i], now_ns));
    }
  }
  void enable() {
    ctl.start_watch(1);
    std::array<CanFrame, 2> start{};
    const std::size_t n = ctl.startup_frames(start);
    for (std::size_t i = 0; i < n; ++i) (void)drive.on_frame(start[i], now_ns);
    ctl.set_enabled(true);
    for (int i = 0; i < 50 && ctl.state() != QddState::kEnabled; ++i) cycle(0.0);
    ASSERT_EQ(ctl.state(), QddState::kEnabled) << to_string(cfg.protocol);
  }
};

class QddDriveTest : public ::testing::TestWithParam<QddProtocol> {};

TEST_P(QddDriveTest, EnablesAppliesTheTorqueAndReadsTheJoint) {
  Pair p(GetParam());
  EXPECT_EQ(p.ctl.state(), QddState::kUnknown);
  p.cycle(0.0);
  EXPECT_FALSE(p.drive.torque_enabled()) << "not enabled before the controller asks";
  p.enable();
  p.cycle(10.0, 0.3, -0.2);
  p.cycle(10.0, 0.3, -0.2);
  EXPECT_TRUE(p.drive.torque_enabled());
  // 10 N m at the joint = 5 N m at the actuator (gear 2); MIT quantizes to
  // 36/4095 N m at the actuator, moteus to 0.01 N m.
  EXPECT_NEAR(p.drive.torque_joint_Nm(), 10.0, 0.02);
  EXPECT_TRUE(p.ctl.feedback_complete());
  const JointFeedback fb = p.ctl.feedback();
  // MIT: 16 bits over +-12.5 rad at the actuator; the others carry floats.
  EXPECT_NEAR(fb.q_rad, 0.3, 2e-4);
  EXPECT_NEAR(fb.dq_rad_s, -0.2, 0.02);
  EXPECT_TRUE(fb.has_torque);
  EXPECT_NEAR(fb.tau_Nm, 10.0, 0.05);
  // Beyond the actuator's limit x gear: the drive applies its limit, never more.
  p.cycle(100.0);
  p.cycle(100.0);
  EXPECT_NEAR(p.drive.torque_joint_Nm(), 32.0, 0.05);
  EXPECT_FALSE(p.ctl.fault_seen());
  EXPECT_FALSE(p.ctl.dropped_out());
}

TEST_P(QddDriveTest, DisableIsConfirmedByTheDrive) {
  Pair p(GetParam());
  p.enable();
  p.cycle(5.0);
  p.ctl.set_enabled(false);
  for (int i = 0; i < 30 && p.ctl.applies_torque(); ++i) p.cycle(5.0);
  EXPECT_EQ(p.ctl.state(), QddState::kDisabled);
  EXPECT_FALSE(p.drive.torque_enabled());
  EXPECT_EQ(p.drive.torque_joint_Nm(), 0.0);
  EXPECT_FALSE(p.ctl.dropped_out()) << "asked for: not a drop-out";
  // The stop frame of a safe stop's end takes the torque off from enabled too.
  Pair q(GetParam());
  q.enable();
  q.cycle(5.0);
  EXPECT_TRUE(q.drive.on_frame(q.ctl.stop_frame(), q.now_ns));
  EXPECT_FALSE(q.drive.torque_enabled());
}

TEST_P(QddDriveTest, ADriveFaultIsReportedAsAFault) {
  Pair p(GetParam());
  p.enable();
  p.cycle(5.0);
  p.drive.raise_fault(GetParam() == QddProtocol::kMoteus ? 35 : 2);  // moteus 35: encoder
  for (int i = 0; i < 20; ++i) p.cycle(5.0);
  EXPECT_TRUE(p.ctl.fault_seen());
  EXPECT_NE(p.ctl.fault_code(), 0U);
  EXPECT_FALSE(p.ctl.dropped_out()) << "a fault is not also a drop-out";
  EXPECT_EQ(p.drive.torque_joint_Nm(), 0.0);
}

TEST_P(QddDriveTest, ASilentDriveLeavesTheFeedbackIncomplete) {
  Pair p(GetParam());
  p.enable();
  p.cycle(5.0);
  EXPECT_TRUE(p.ctl.feedback_complete());
  p.drive_answers = false;
  p.cycle(5.0);
  // What CanRobotBus's feedback watchdog counts (rt.feedback_timeout_ms).
  EXPECT_FALSE(p.ctl.feedback_complete());
  EXPECT_FALSE(p.ctl.any_feedback());
  // ODrive also has a heartbeat consumer (50 ms by default).
  for (int i = 0; i < 60; ++i) p.cycle(5.0);
  EXPECT_EQ(p.ctl.heartbeat_expired(p.now_ns), GetParam() == QddProtocol::kOdrive);
}

TEST_P(QddDriveTest, TheDrivesOwnWatchdogTakesTheTorqueOffWhenTheControllerFallsSilent) {
  Pair p(GetParam());
  p.enable();
  p.cycle(8.0);
  p.cycle(8.0);
  ASSERT_TRUE(p.drive.torque_enabled());
  p.controller_sends = false;
  const std::int64_t last_ns = p.now_ns;
  std::int64_t off_ns = -1;
  for (int i = 0; i < 300 && off_ns < 0; ++i) {
    p.cycle(8.0);
    if (!p.drive.torque_enabled()) off_ns = p.now_ns;
  }
  ASSERT_GE(off_ns, 0) << "the watchdog never fired";
  // watchdog_s = 0.1 (moteus: written in every command as register 0x027).
  EXPECT_GE(off_ns - last_ns, 100'000'000);
  EXPECT_LE(off_ns - last_ns, 101'000'000);
  EXPECT_EQ(p.drive.torque_joint_Nm(), 0.0);
  if (GetParam() == QddProtocol::kMoteus) {
    EXPECT_DOUBLE_EQ(p.drive.moteus_watchdog_s(), 0.1);
  }
  // moteus (mode 11) and ODrive (watchdog error) report it: with the
  // controller back, the next answers say so. MIT's reply has no mode.
  p.controller_sends = true;
  p.cycle(8.0);
  for (int i = 0; i < 20; ++i) p.cycle(8.0);
  if (GetParam() == QddProtocol::kMoteus) {
    EXPECT_TRUE(p.ctl.fault_seen());
    EXPECT_EQ(p.ctl.fault_code() >> 8, moteus_mode::kTimeout);
  } else if (GetParam() == QddProtocol::kOdrive) {
    EXPECT_TRUE(p.ctl.fault_seen());
    EXPECT_EQ(p.ctl.fault_code() & odrive_error::kWatchdogTimerExpired, odrive_error::kWatchdogTimerExpired);
  } else {
    // The Katz firmware stays in motor mode at zero commands and resumes on
    // the next valid command.
    EXPECT_TRUE(p.drive.torque_enabled());
  }
}

TEST_P(QddDriveTest, LeavingEnabledUnaskedIsADropOutWhereTheProtocolSaysSo) {
  Pair p(GetParam());
  p.enable();
  p.cycle(5.0);
  // Another master on the bus stops the drive (moteus stop, ODrive idle).
  const CanFrame other =
      GetParam() == QddProtocol::kMoteus   ? encode_moteus_command(9, p.cfg.id, MoteusCommand{})
      : GetParam() == QddProtocol::kOdrive ? encode_odrive_set_axis_state(p.cfg.id, odrive_axis_state::kIdle)
                                           : encode_mit_special(p.cfg.id, MitSpecial::kExitMotorMode);
  EXPECT_TRUE(p.drive.on_frame(other, p.now_ns));
  for (int i = 0; i < 20; ++i) p.cycle(5.0);
  // moteus takes the next position command again (the drop-out is latched
  // here and the safe stop follows); ODrive is never asked again.
  EXPECT_EQ(p.drive.torque_enabled(), GetParam() == QddProtocol::kMoteus);
  EXPECT_FALSE(p.ctl.fault_seen());
  // An MIT reply carries no mode: the controller cannot tell (docs/drives.md).
  EXPECT_EQ(p.ctl.dropped_out(), GetParam() != QddProtocol::kMit);
}

INSTANTIATE_TEST_SUITE_P(Protocols, QddDriveTest,
                         ::testing::Values(QddProtocol::kMit, QddProtocol::kMoteus, QddProtocol::kOdrive),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

TEST(QddDriveOdrive, GetErrorMapsToAFault) {
  QddDrive d(config_of(QddProtocol::kOdrive));
  EXPECT_TRUE(d.on_frame(encode_odrive_error(3, {}), 1));
  EXPECT_FALSE(d.fault_seen()) << "no error, no fault";
  EXPECT_FALSE(d.on_frame(encode_odrive_error(4, {0x20, 0}), 1)) << "another node's";
  EXPECT_TRUE(d.on_frame(encode_odrive_error(3, {0, odrive_error::kWatchdogTimerExpired}), 1));
  EXPECT_TRUE(d.fault_seen());
  EXPECT_EQ(d.fault_code(), odrive_error::kWatchdogTimerExpired);
  EXPECT_FALSE(d.any_feedback()) << "an error message is not feedback";
}

TEST(QddCycleFrames, ListTheCycleAtItsWorst) {
  std::array<QddFrameSpec, 8> f{};
  QddConfig mit = config_of(QddProtocol::kMit);
  ASSERT_EQ(qdd_cycle_frames(mit, 1e-3, f), 2U);
  EXPECT_EQ(f[0].id, 3U);
  EXPECT_EQ(f[0].len, 8);
  EXPECT_EQ(f[1].id, 0U);
  EXPECT_EQ(f[1].len, 8);  // reply_bytes 8 (CubeMars)
  QddConfig moteus = config_of(QddProtocol::kMoteus);
  ASSERT_EQ(qdd_cycle_frames(moteus, 1e-3, f), 2U);
  EXPECT_TRUE(f[0].extended && f[0].fd);
  EXPECT_EQ(f[0].len, 24);
  EXPECT_EQ(f[1].len, 20);
  QddConfig odrive = config_of(QddProtocol::kOdrive);
  ASSERT_EQ(qdd_cycle_frames(odrive, 1e-3, f), 4U);
  EXPECT_EQ(f[0].id, odrive_id(3, odrive_cmd::kSetInputTorque));  // or a request in its place: one frame
  EXPECT_DOUBLE_EQ(f[0].per_cycle, 1.0);
  EXPECT_DOUBLE_EQ(f[3].per_cycle, 0.1);  // heartbeat every 10 ms
}

}  // namespace
}  // namespace tandem::drivers
