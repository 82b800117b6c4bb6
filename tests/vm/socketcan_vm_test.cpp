// SocketCanBus on real SocketCAN (vcan0, vcan1). Runs inside the VM of
// scripts/vcan-vm (or directly on a host with vcan), see tests/vm/CMakeLists.txt.
#include "drivers/can/socket_can_bus.hpp"
#include "rt/periodic_clock.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <memory>
#include <vector>

namespace tandem::drivers {
namespace {

std::unique_ptr<SocketCanBus> open_bus(const char* ifn, std::vector<CanFilter> filters = {}, int rcvbuf = 0) {
  SocketCanConfig c;
  c.interface = ifn;
  c.filters = std::move(filters);
  c.receive_buffer_bytes = rcvbuf;
  auto bus = std::make_unique<SocketCanBus>(c);
  bus->configure();
  return bus;
}

// Receives until `want` frames arrived or 1 s passed (vcan delivers at once;
// the deadline only guards against a hang).
std::vector<CanFrame> receive_n(CanBus& bus, std::size_t want) {
  std::vector<CanFrame> got;
  const std::int64_t deadline = rt::monotonic_ns() + 1'000'000'000;
  CanFrame buf[16];
  while (got.size() < want && rt::monotonic_ns() < deadline) {
    std::size_t n = 0;
    EXPECT_EQ(bus.receive(buf, n), CanStatus::kOk);
    got.insert(got.end(), buf, buf + n);
  }
  return got;
}

CanFrame frame(std::uint32_t id, std::uint8_t len, bool fd = false, bool brs = false) {
  CanFrame f;
  f.id = id;
  f.extended = id > 0x7FF;
  f.len = len;
  f.fd = fd;
  f.brs = brs;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(id + i);
  return f;
}

TEST(SocketCanVm, ClassicalFdAndExtendedRoundTrip) {
  auto tx = open_bus("vcan0");
  auto rx = open_bus("vcan0");
  const CanFrame sent[] = {frame(0x123, 8), frame(0x1ABCDE, 5), frame(0x181, 64, true, true),
                           frame(0x7FF, 12, true)};
  const std::int64_t t0 = rt::monotonic_ns();
  std::size_t n = 0;
  ASSERT_EQ(tx->send(sent, n), CanStatus::kOk);
  ASSERT_EQ(n, 4U);
  const auto got = receive_n(*rx, 4);
  ASSERT_EQ(got.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(got[i].id, sent[i].id);
    EXPECT_EQ(got[i].extended, sent[i].extended);
    EXPECT_EQ(got[i].fd, sent[i].fd);
    EXPECT_EQ(got[i].brs, sent[i].brs);
    EXPECT_EQ(got[i].len, sent[i].len);
    EXPECT_TRUE(std::equal(got[i].data.begin(), got[i].data.begin() + got[i].len, sent[i].data.begin()));
    // Kernel receive stamp, moved to CLOCK_MONOTONIC: between send and now
    // (10 ms of slack for the realtime->monotonic offset and TCG jitter).
    EXPECT_GE(got[i].stamp_ns, t0 - 10'000'000);
    EXPECT_LE(got[i].stamp_ns, rt::monotonic_ns() + 10'000'000);
  }
  EXPECT_EQ(rx->health().state, BusState::kErrorActive);
}

TEST(SocketCanVm, ReceiveFiltersFromConfig) {
  auto tx = open_bus("vcan0");
  auto rx = open_bus("vcan0", {{0x181, 0x7FF}, {0x280, 0x780}});  // 0x181 and 0x280..0x2FF
  const CanFrame sent[] = {frame(0x180, 2), frame(0x181, 2), frame(0x282, 2), frame(0x381, 2),
                           frame(0x181 | 0x100000, 2)};  // extended id with the same low bits
  std::size_t n = 0;
  ASSERT_EQ(tx->send(sent, n), CanStatus::kOk);
  const auto got = receive_n(*rx, 3);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].id, 0x181U);
  EXPECT_EQ(got[1].id, 0x282U);
}

TEST(SocketCanVm, BatchedSendAndReceivePreserveOrder) {
  auto tx = open_bus("vcan0");
  auto rx = open_bus("vcan0");
  std::vector<CanFrame> sent;
  for (std::uint32_t i = 0; i < 100; ++i) sent.push_back(frame(0x100 + i, 8, (i % 2) == 0));
  std::size_t n = 0;
  ASSERT_EQ(tx->send(sent, n), CanStatus::kOk) << "100 frames = 4 sendmmsg batches";
  ASSERT_EQ(n, 100U);
  std::vector<CanFrame> got(100);
  std::size_t total = 0;
  const std::int64_t deadline = rt::monotonic_ns() + 1'000'000'000;
  while (total < 100 && rt::monotonic_ns() < deadline) {
    std::size_t k = 0;
    ASSERT_EQ(rx->receive(std::span<CanFrame>(got).subspan(total), k), CanStatus::kOk);
    total += k;
  }
  ASSERT_EQ(total, 100U);
  for (std::uint32_t i = 0; i < 100; ++i) EXPECT_EQ(got[i].id, 0x100 + i);
}

TEST(SocketCanVm, EmptyReceiveDoesNotWait) {
  auto rx = open_bus("vcan1");
  CanFrame buf[8];
  std::size_t n = 99;
  const std::int64_t t0 = rt::monotonic_ns();
  ASSERT_EQ(rx->receive(buf, n), CanStatus::kOk);
  EXPECT_EQ(n, 0U);
  EXPECT_LT(rt::monotonic_ns() - t0, 50'000'000) << "non-blocking (50 ms allows for emulation)";
}

TEST(SocketCanVm, InterfacesAreSeparateBuses) {
  auto tx0 = open_bus("vcan0");
  auto rx1 = open_bus("vcan1");
  auto rx0 = open_bus("vcan0");
  const CanFrame f = frame(0x55, 1);
  std::size_t n = 0;
  ASSERT_EQ(tx0->send({&f, 1}, n), CanStatus::kOk);
  EXPECT_EQ(receive_n(*rx0, 1).size(), 1U);
  CanFrame buf[4];
  ASSERT_EQ(rx1->receive(buf, n), CanStatus::kOk);
  EXPECT_EQ(n, 0U);
}

TEST(SocketCanVm, ReceiveOverrunIsCounted) {
  auto tx = open_bus("vcan0");
  auto rx = open_bus("vcan0", {}, 4096);  // room for a handful of frames only
  std::vector<CanFrame> burst(500, frame(0x10, 8));
  std::size_t n = 0;
  ASSERT_EQ(tx->send(burst, n), CanStatus::kOk);
  const auto got = receive_n(*rx, 500);
  EXPECT_LT(got.size(), 500U);
  // The kernel's drop counter (SO_RXQ_OVFL) rides on the next frame it
  // queues: one more frame after the burst brings the count.
  const CanFrame one = frame(0x11, 1);
  ASSERT_EQ(tx->send({&one, 1}, n), CanStatus::kOk);
  const auto last = receive_n(*rx, 1);
  ASSERT_EQ(last.size(), 1U);
  EXPECT_EQ(last[0].id, 0x11U);
  EXPECT_EQ(rx->health().rx_overruns, 500U - got.size()) << "every dropped frame is counted";
}

// An error frame as the CAN controller driver would report it; vcan carries
// what a raw socket writes, which is how these reach the receiver here.
void inject_error_frame(canid_t cls, std::uint8_t d1, std::uint8_t tec, std::uint8_t rec) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = static_cast<int>(if_nametoindex("vcan1"));
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  can_frame e{};
  e.can_id = CAN_ERR_FLAG | cls | CAN_ERR_CNT;
  e.len = CAN_ERR_DLC;
  e.data[1] = d1;
  e.data[6] = tec;
  e.data[7] = rec;
  ASSERT_EQ(write(s, &e, sizeof e), static_cast<ssize_t>(sizeof e));
  close(s);
}

TEST(SocketCanVm, ErrorFramesSetBusState) {
  auto bus = open_bus("vcan1");
  inject_error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, 130, 3);
  auto got = receive_n(*bus, 1);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_TRUE(got[0].error);
  EXPECT_EQ(bus->health().state, BusState::kErrorPassive);
  EXPECT_EQ(bus->health().tx_error_count, 130);
  EXPECT_EQ(bus->health().rx_error_count, 3);
  inject_error_frame(CAN_ERR_BUSOFF, 0, 255, 0);
  ASSERT_EQ(receive_n(*bus, 1).size(), 1U);
  EXPECT_EQ(bus->health().state, BusState::kBusOff);
  EXPECT_EQ(bus->health().bus_off_count, 1U);
  const CanFrame f = frame(0x10, 1);
  std::size_t n = 0;
  EXPECT_EQ(bus->send({&f, 1}, n), CanStatus::kBusOff) << "nothing is written while bus-off";
  inject_error_frame(CAN_ERR_RESTARTED, 0, 0, 0);
  ASSERT_EQ(receive_n(*bus, 1).size(), 1U);
  EXPECT_EQ(bus->health().state, BusState::kErrorActive);
  EXPECT_EQ(bus->send({&f, 1}, n), CanStatus::kOk);
  EXPECT_EQ(bus->health().error_frames, 3U);
}

TEST(SocketCanVm, MissingInterfaceIsAPreciseError) {
  SocketCanConfig c;
  c.interface = "can7";
  SocketCanBus bus(c);
  try {
    bus.configure();
    FAIL() << "configure() must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("socketcan can7: no such interface"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(bus.configured());
}

TEST(SocketCanVm, RoundTripLatencyFigure) {
  // 64-byte FD frames, write on one socket, read on another (as TESTBED.md's
  // can_rtt). Emulated CPU: the figure is for comparisons, not RT claims.
  auto tx = open_bus("vcan0");
  auto rx = open_bus("vcan0", {{0x321, 0x7FF}});
  constexpr int kFrames = 5000;
  std::vector<double> us;
  us.reserve(kFrames);
  int bad = 0;
  for (int i = 0; i < kFrames; ++i) {
    CanFrame f = frame(0x321, 64, true, true);
    f.data[0] = static_cast<std::uint8_t>(i);
    std::size_t n = 0;
    const std::int64_t t = rt::monotonic_ns();
    ASSERT_EQ(tx->send({&f, 1}, n), CanStatus::kOk);
    CanFrame r;
    std::size_t k = 0;
    while (k == 0 && rt::monotonic_ns() - t < 1'000'000'000)
      ASSERT_EQ(rx->receive({&r, 1}, k), CanStatus::kOk);
    us.push_back(static_cast<double>(rt::monotonic_ns() - t) / 1000.0);
    if (k != 1 || r.len != 64 || r.data[0] != f.data[0]) ++bad;
  }
  std::sort(us.begin(), us.end());
  std::printf(
      "RESULT socketcan_rtt iface=vcan0 frames=%d fd_len=64 bad=%d rtt_us p50=%.1f p99=%.1f max=%.1f\n",
      kFrames, bad, us[kFrames / 2], us[kFrames * 99 / 100], us.back());
  EXPECT_EQ(bad, 0);
  EXPECT_LT(us[kFrames / 2], 5000.0) << "a median above 5 ms means frames are waited on, not polled";
}

}  // namespace
}  // namespace tandem::drivers
