#include "drivers/motor/cia402.hpp"

#include <gtest/gtest.h>

namespace tandem::drivers {
namespace {

namespace cw = controlword;

TEST(Cia402, StatuswordDecodingByTableMasks) {
  EXPECT_EQ(decode_statusword(0x0000), Cia402State::kNotReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0250), Cia402State::kSwitchOnDisabled);  // + voltage, remote bits
  EXPECT_EQ(decode_statusword(0x0231), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), Cia402State::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0237), Cia402State::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x0217), Cia402State::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x021F), Cia402State::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(0x0218), Cia402State::kFault);
}

TEST(Cia402, DeviceTransitionsByControlword) {
  Cia402Device d;
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
  d.apply_controlword(cw::kSwitchOn);
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled) << "switch on needs ready-to-switch-on first";
  d.apply_controlword(cw::kShutdown);  // 2
  EXPECT_EQ(d.state(), Cia402State::kReadyToSwitchOn);
  d.apply_controlword(cw::kSwitchOn);  // 3
  EXPECT_EQ(d.state(), Cia402State::kSwitchedOn);
  d.apply_controlword(cw::kEnableOperation);  // 4
  EXPECT_EQ(d.state(), Cia402State::kOperationEnabled);
  EXPECT_TRUE(d.torque_enabled());
  d.apply_controlword(cw::kSwitchOn);  // 5
  EXPECT_EQ(d.state(), Cia402State::kSwitchedOn);
  d.apply_controlword(cw::kShutdown);  // 6
  EXPECT_EQ(d.state(), Cia402State::kReadyToSwitchOn);
  d.apply_controlword(cw::kDisableVoltage);  // 7
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
  for (auto c : {cw::kShutdown, cw::kSwitchOn, cw::kEnableOperation}) d.apply_controlword(c);
  d.apply_controlword(cw::kQuickStop);  // 11
  EXPECT_EQ(d.state(), Cia402State::kQuickStopActive);
  EXPECT_FALSE(d.torque_enabled());
  d.apply_controlword(cw::kDisableVoltage);  // 12
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
  for (auto c : {cw::kShutdown, cw::kSwitchOn, cw::kEnableOperation}) d.apply_controlword(c);
  d.apply_controlword(cw::kShutdown);  // 8
  EXPECT_EQ(d.state(), Cia402State::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(d.statusword()), d.state());
}

TEST(Cia402, FaultNeedsRisingEdgeOfResetBit) {
  Cia402Device d;
  for (auto c : {cw::kShutdown, cw::kSwitchOn, cw::kEnableOperation}) d.apply_controlword(c);
  d.raise_fault(0x2310);  // 13
  EXPECT_EQ(d.state(), Cia402State::kFaultReactionActive);
  EXPECT_EQ(decode_statusword(d.statusword()), Cia402State::kFaultReactionActive);
  EXPECT_FALSE(d.torque_enabled());
  d.apply_controlword(cw::kEnableOperation);  // 14 happens, enable is ignored in fault
  EXPECT_EQ(d.state(), Cia402State::kFault);
  d.apply_controlword(cw::kFaultReset | cw::kEnableOperation);  // rising edge: 15
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
  EXPECT_EQ(d.error_code(), 0);
  d.raise_fault(0x5530);
  d.complete_fault_reaction();
  d.apply_controlword(cw::kFaultReset);  // bit 7 was already high: no edge
  EXPECT_EQ(d.state(), Cia402State::kFault);
  d.apply_controlword(cw::kDisableVoltage);
  d.apply_controlword(cw::kFaultReset);
  EXPECT_EQ(d.state(), Cia402State::kSwitchOnDisabled);
}

TEST(Cia402, MasterWalksDeviceToOperationAndBack) {
  Cia402Device d;
  Cia402Master m;
  m.set_enabled(true);
  int cycles = 0;
  while (d.state() != Cia402State::kOperationEnabled && cycles < 10) {
    d.apply_controlword(m.update(d.statusword()));
    ++cycles;
  }
  EXPECT_EQ(d.state(), Cia402State::kOperationEnabled);
  EXPECT_EQ(cycles, 3) << "shutdown, switch on, enable operation";
  m.set_enabled(false);
  for (int i = 0; i < 3; ++i) d.apply_controlword(m.update(d.statusword()));
  EXPECT_EQ(d.state(), Cia402State::kReadyToSwitchOn);
}

TEST(Cia402, MasterLeavesFaultAloneUntilResetRequested) {
  Cia402Device d;
  Cia402Master m;
  m.set_enabled(true);
  for (int i = 0; i < 3; ++i) d.apply_controlword(m.update(d.statusword()));
  d.raise_fault(0x7500);
  for (int i = 0; i < 20; ++i) d.apply_controlword(m.update(d.statusword()));
  EXPECT_EQ(d.state(), Cia402State::kFault) << "never resumes on its own";
  m.request_fault_reset();
  for (int i = 0; i < 5; ++i) d.apply_controlword(m.update(d.statusword()));
  EXPECT_EQ(d.state(), Cia402State::kOperationEnabled);
}

}  // namespace
}  // namespace tandem::drivers
