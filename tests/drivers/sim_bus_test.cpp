#include "drivers/can/sim_bus.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <ctime>
#include <thread>

#include "rt/periodic_clock.hpp"
#include "tests/drivers/sim_bus_fixture.hpp"

namespace tandem::drivers {
namespace {

using testing::drain;
using testing::make_frame;
using testing::send_one;
using testing::SimBusTest;

TEST_F(SimBusTest, FrameTakesItsExactBitTimeOnTheWire) {
  auto a = bus_->attach("a");
  auto b = bus_->attach("b");
  CanFrame f = make_frame(0x000, 0);
  send_one(*a, f);  // queued at t = 0
  bus_->set_time_ns(49'999);
  EXPECT_TRUE(drain(*b).empty()) << "delivered before its end of frame";
  bus_->set_time_ns(53'000);
  auto got = drain(*b);
  ASSERT_EQ(got.size(), 1U);
  // 53 bits (hand count in bit_timing_test) minus the 3-bit IFS: end of frame at 50 us.
  EXPECT_EQ(got[0].stamp_ns, 50'000);
  EXPECT_TRUE(drain(*a).empty()) << "a node does not receive its own frames";
}

TEST_F(SimBusTest, ArbitrationLowestKeyFirstAndBackToBack) {
  auto n1 = bus_->attach("n1");
  auto n2 = bus_->attach("n2");
  auto n3 = bus_->attach("n3");
  auto n4 = bus_->attach("n4");
  auto mon = bus_->attach("monitor");
  auto blocker = bus_->attach("blocker");
  // The blocker's frame takes the idle wire at t = 0; the four queued while
  // it is on the wire arbitrate when it ends.
  send_one(*blocker, make_frame(0x7FF, 0));
  const std::int64_t blocked_ns = frame_duration_ns(frame_bits(make_frame(0x7FF, 0)), {1'000'000, 0});
  send_one(*n1, make_frame(0x300, 8));
  send_one(*n2, make_frame(0x100 << 18 | 0x5, 8));  // extended, same base id as 0x100
  send_one(*n3, make_frame(0x100, 8));
  send_one(*n4, make_frame(0x200, 8));
  bus_->set_time_ns(1'000'000);
  auto got = drain(*mon);
  ASSERT_EQ(got.size(), 5U);
  EXPECT_EQ(got.front().id, 0x7FFU);
  got.erase(got.begin());
  EXPECT_EQ(got[0].id, 0x100U);
  EXPECT_FALSE(got[0].extended);
  EXPECT_EQ(got[1].id, 0x100U << 18 | 0x5);
  EXPECT_EQ(got[2].id, 0x200U);
  EXPECT_EQ(got[3].id, 0x300U);
  // Each frame starts when the previous one's IFS ends.
  std::int64_t t = blocked_ns;
  for (const CanFrame& f : got) {
    const std::int64_t d = frame_duration_ns(frame_bits(f), {1'000'000, 0});
    EXPECT_EQ(f.stamp_ns, t + d - 3'000) << std::hex << f.id;
    t += d;
  }
  const SimBusStats s = bus_->stats();
  EXPECT_EQ(s.frames, 5U);
  EXPECT_EQ(s.busy_ns, t);
}

TEST_F(SimBusTest, FramesQueuedLaterWaitForTheWire) {
  auto a = bus_->attach("a");
  auto b = bus_->attach("b");
  auto mon = bus_->attach("monitor");
  send_one(*a, make_frame(0x700, 8));  // low priority, starts at 0
  bus_->set_time_ns(10'000);
  send_one(*b, make_frame(0x001, 8));  // high priority but the wire is busy
  bus_->set_time_ns(1'000'000);
  auto got = drain(*mon);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].id, 0x700U) << "no preemption of a frame on the wire";
  EXPECT_EQ(got[1].id, 0x001U);
  const std::int64_t d0 = frame_duration_ns(frame_bits(got[0]), {1'000'000, 0});
  const std::int64_t d1 = frame_duration_ns(frame_bits(got[1]), {1'000'000, 0});
  EXPECT_EQ(got[1].stamp_ns, d0 + d1 - 3'000);
}

TEST_F(SimBusTest, FiltersAndFdPayload) {
  auto a = bus_->attach("a");
  const CanFilter only_0x181[] = {{0x181, 0x7FF}};
  auto b = bus_->attach("b", only_0x181);
  CanFrame fd = make_frame(0x181, 64, 0xA5);
  fd.fd = true;
  fd.brs = true;
  send_one(*a, make_frame(0x182, 8));
  send_one(*a, fd);
  bus_->set_time_ns(1'000'000);
  auto got = drain(*b);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].id, 0x181U);
  EXPECT_TRUE(got[0].fd);
  EXPECT_EQ(got[0].len, 64);
  EXPECT_EQ(got[0].data[63], 0xA5);
  const auto st = bus_->stats();
  ASSERT_EQ(st.nodes.size(), 2U);
  EXPECT_EQ(st.nodes[0].tx_frames, 2U);
  EXPECT_EQ(st.nodes[1].rx_frames, 1U);
}

TEST_F(SimBusTest, FullTxQueueIsReportedNotWaitedOn) {
  auto a = bus_->attach("a");
  std::vector<CanFrame> many(SimBus::kTxDepth + 5, make_frame(0x10, 8));
  std::size_t sent = 0;
  EXPECT_EQ(a->send(many, sent), CanStatus::kTxQueueFull);
  EXPECT_EQ(sent, SimBus::kTxDepth);
  EXPECT_EQ(a->health().tx_queue_full, 5U);
}

TEST_F(SimBusTest, DuplicateNodeNameIsRefused) {
  auto a = bus_->attach("drive1");
  EXPECT_THROW((void)bus_->attach("drive1"), std::runtime_error);
}

TEST_F(SimBusTest, SharedBetweenProcesses) {
  auto ctl = bus_->attach("controller");
  const std::string name = bus_->name();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // Plant process: echo every frame back with id + 0x80.
    int rc = 1;
    try {
      auto bus = SimBus::open(name);
      auto plant = bus->attach("plant");
      int echoed = 0;
      const std::int64_t deadline = rt::monotonic_ns() + 10'000'000'000;
      while (echoed < 3 && rt::monotonic_ns() < deadline) {
        CanFrame buf[4];
        std::size_t n = 0;
        if (plant->receive(buf, n) != CanStatus::kOk) break;
        for (std::size_t i = 0; i < n; ++i) {
          buf[i].id += 0x80;
          std::size_t sent = 0;
          if (plant->send({&buf[i], 1}, sent) == CanStatus::kOk) ++echoed;
        }
        if (n == 0) std::this_thread::yield();
      }
      // Detaching drops queued frames: stay until the last echo is on the wire.
      auto transmitted = [&] {
        return bus->stats().nodes.at(static_cast<std::size_t>(plant->slot())).tx_frames;
      };
      while (transmitted() < 3 && rt::monotonic_ns() < deadline) std::this_thread::yield();
      rc = echoed == 3 && transmitted() == 3 ? 0 : 2;
    } catch (...) {
      rc = 3;
    }
    _exit(rc);
  }
  // Wait until the plant is attached, then run three exchanges.
  for (int i = 0; i < 100000 && bus_->node_slot("plant") < 0; ++i) std::this_thread::yield();
  ASSERT_GE(bus_->node_slot("plant"), 0);
  std::int64_t t = 0;
  std::vector<CanFrame> got;
  for (std::uint32_t k = 0; k < 3; ++k) {
    send_one(*ctl, make_frame(0x200 + k, 4));
    const std::int64_t deadline = rt::monotonic_ns() + 10'000'000'000;
    while (got.size() <= k && rt::monotonic_ns() < deadline) {
      t += 10'000;
      bus_->set_time_ns(t);
      auto f = drain(*ctl);
      got.insert(got.end(), f.begin(), f.end());
      if (got.size() <= k) std::this_thread::yield();
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ASSERT_EQ(got.size(), 3U);
  for (std::uint32_t k = 0; k < 3; ++k) EXPECT_EQ(got[k].id, 0x280 + k);
}

class SimBusWallClock : public SimBusTest {
 protected:
  SimBusConfig config() const override {
    SimBusConfig c;
    c.rates = {500'000, 0};
    c.clock = BusClock::kWall;
    return c;
  }
};

TEST_F(SimBusWallClock, DeliveryStampFollowsMonotonicClock) {
  auto a = bus_->attach("a");
  auto b = bus_->attach("b");
  const std::int64_t t0 = bus_->now_ns();
  send_one(*a, make_frame(0x123, 8));
  std::vector<CanFrame> got;
  for (int i = 0; i < 100000 && got.empty(); ++i) got = drain(*b);
  ASSERT_EQ(got.size(), 1U);
  const std::int64_t d = frame_duration_ns(frame_bits(got[0]), {500'000, 0});
  EXPECT_GE(got[0].stamp_ns, t0 + d - 6'000);
  EXPECT_LE(got[0].stamp_ns, bus_->now_ns());
}

}  // namespace
}  // namespace tandem::drivers
