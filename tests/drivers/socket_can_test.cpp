// The parts of SocketCanBus that need no CAN interface; the bus itself is
// tested on vcan in tests/vm.
#include "drivers/can/socket_can_bus.hpp"

#include <gtest/gtest.h>

#include <cerrno>

#include "drivers/can/error_frame.hpp"

namespace tandem::drivers {
namespace {

TEST(SocketCan, SendErrnoMapping) {
  EXPECT_EQ(classify_send_errno(ENOBUFS), CanStatus::kTxQueueFull)
      << "full tx queue: reported, not waited on";
  EXPECT_EQ(classify_send_errno(EAGAIN), CanStatus::kTxQueueFull);
  EXPECT_EQ(classify_send_errno(ENETDOWN), CanStatus::kBusOff);
  EXPECT_EQ(classify_send_errno(EBADF), CanStatus::kIoError);
}

TEST(SocketCan, ErrorFrameDecoding) {
  BusHealth h;
  CanFrame e;
  e.error = true;
  e.id = can_err::kCrtl | can_err::kCnt;
  e.data[1] = can_err::kCrtlRxPassive;
  e.data[6] = 12;
  e.data[7] = 128;
  apply_error_frame(e, h);
  EXPECT_EQ(h.state, BusState::kErrorPassive);
  EXPECT_EQ(h.rx_error_count, 128);
  EXPECT_EQ(h.tx_error_count, 12);
  e.id = can_err::kBusOff;
  apply_error_frame(e, h);
  apply_error_frame(e, h);
  EXPECT_EQ(h.state, BusState::kBusOff);
  EXPECT_EQ(h.bus_off_count, 1U) << "one bus-off event, reported twice";
  e.id = can_err::kRestarted;
  apply_error_frame(e, h);
  EXPECT_EQ(h.state, BusState::kErrorActive);
  EXPECT_EQ(h.error_frames, 4U);
  CanFrame data;
  apply_error_frame(data, h);
  EXPECT_EQ(h.error_frames, 4U) << "data frames are not error frames";
}

TEST(SocketCan, NotConfiguredAndUnavailableAreReported) {
  SocketCanConfig c;
  c.interface = "tandem-none0";
  SocketCanBus bus(c);
  CanFrame f;
  std::size_t n = 1;
  EXPECT_EQ(bus.send({&f, 1}, n), CanStatus::kNotActive);
  EXPECT_EQ(n, 0U);
  // This host has no AF_CAN or no such interface: either way a message naming it.
  try {
    bus.configure();
    FAIL() << "configure() must throw for a missing interface";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("socketcan tandem-none0: "), std::string::npos) << e.what();
  }
  c.interface = "name-longer-than-ifnamsiz";
  SocketCanBus bad(c);
  EXPECT_THROW(bad.configure(), std::runtime_error);
}

}  // namespace
}  // namespace tandem::drivers
