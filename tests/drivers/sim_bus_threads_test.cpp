// SimBus shared by threads (as by processes): a sender, a receiver and a
// tool thread reading statistics, on a wall-clock bus. Runs under the tsan
// preset (label tsan) to check the lock-free rings and the wire lock.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/sim_bus.hpp"
#include "rt/periodic_clock.hpp"

namespace tandem::drivers {
namespace {

TEST(SimBusThreads, SenderReceiverAndToolConcurrently) {
  constexpr std::uint32_t kFrames = 2000;
  SimBusConfig c;
  c.rates = {1'000'000, 4'000'000};
  auto bus = SimBus::create("threads-" + std::to_string(getpid()), c);
  auto tx = bus->attach("sender");
  auto rx = bus->attach("receiver");
  std::atomic<bool> done{false};
  std::uint64_t queue_full = 0;

  std::thread sender([&] {
    for (std::uint32_t i = 0; i < kFrames;) {
      CanFrame f;
      f.id = 0x100 + (i % 16);
      f.fd = (i % 3) == 0;
      f.brs = f.fd;
      f.len = f.fd ? 16 : 8;
      f.data[0] = static_cast<std::uint8_t>(i & 0xFF);
      f.data[1] = static_cast<std::uint8_t>(i >> 8);
      std::size_t sent = 0;
      if (tx->send({&f, 1}, sent) == CanStatus::kTxQueueFull) ++queue_full;
      i += static_cast<std::uint32_t>(sent);
      if (sent == 0) std::this_thread::yield();
    }
  });
  std::vector<std::uint32_t> seq;
  std::thread receiver([&] {
    const std::int64_t deadline = rt::monotonic_ns() + 60'000'000'000;
    CanFrame buf[32];
    while (seq.size() < kFrames && rt::monotonic_ns() < deadline) {
      std::size_t n = 0;
      ASSERT_EQ(rx->receive(buf, n), CanStatus::kOk);
      for (std::size_t i = 0; i < n; ++i)
        seq.push_back(buf[i].data[0] | (std::uint32_t{buf[i].data[1]} << 8));
      if (n == 0) std::this_thread::yield();
    }
  });
  std::uint64_t polls = 0;
  std::thread tool([&] {
    while (!done.load()) {
      (void)bus->advance();
      const SimBusStats s = bus->stats();
      if (s.nodes.size() == 2) ++polls;
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  });
  sender.join();
  receiver.join();
  done = true;
  tool.join();

  ASSERT_EQ(seq.size(), kFrames);
  // One sender: its queue is FIFO and frames with different ids do not
  // overtake each other on the wire (one transmitter).
  for (std::uint32_t i = 0; i < kFrames; ++i) ASSERT_EQ(seq[i], i) << "at " << i;
  EXPECT_EQ(rx->health().rx_overruns, 0U);
  EXPECT_EQ(bus->stats().nodes[0].tx_frames, kFrames);
  EXPECT_GT(polls, 0U);
  EXPECT_EQ(tx->health().tx_queue_full, queue_full) << "every refused frame counted";
}

}  // namespace
}  // namespace tandem::drivers
