// bench_can_cycle [CYCLES]: the controller's CAN work per 1 kHz cycle for a
// whole vehicle (6 CST arm drives, base drive, F/T sensor: 17 frames in, 7
// out) on the simulated bus, against DESIGN.md's budgets (receive + decode
// <= 20 us, encode + send <= 20 us). Baseline measured in the same run:
// copying the same 17 + 7 frames (memcpy of 24 CanFrame), so the ratio says
// what the protocol work costs above moving the bytes. Also the exact bit
// count of one frame (stuffing + CRC), and the SimBus wire run for the 17
// feedback frames (in lock-step it runs in set_time_ns; on a wall-clock bus
// in whichever participant's send/receive comes first).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "drivers/can/bit_timing.hpp"
#include "rt/periodic_clock.hpp"
#include "tests/drivers/can_cycle_fixture.hpp"

namespace {

struct Stats {
  double p50, p99, max;
};
Stats stats(std::vector<double>& v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[v.size() * 99 / 100], v.back()};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tandem::drivers;
  const int cycles = argc > 1 ? std::atoi(argv[1]) : 20000;
  testing::CanCycleRig rig("bench-" + std::to_string(getpid()));
  for (int i = 0; i < 50; ++i) (void)rig.cycle(1.0);

  std::vector<double> rx_us, tx_us, base_us, bits_ns, wire_us;
  std::vector<CanFrame> src(24), dst(24);
  for (std::size_t i = 0; i < src.size(); ++i) src[i].id = static_cast<std::uint32_t>(0x181 + i);
  volatile std::uint32_t sink = 0;
  for (int i = 0; i < cycles; ++i) {
    rig.controller_sync();
    rig.step_time(50'000);
    rig.plant_step();
    std::int64_t t0 = tandem::rt::monotonic_ns();
    rig.step_time(3'000'000);  // arbitration + delivery of the 17 TPDO/F/T frames
    wire_us.push_back(static_cast<double>(tandem::rt::monotonic_ns() - t0) / 1e3);
    t0 = tandem::rt::monotonic_ns();
    const std::size_t got = rig.controller_receive();
    std::int64_t t1 = tandem::rt::monotonic_ns();
    (void)rig.controller_send(2.0);
    std::int64_t t2 = tandem::rt::monotonic_ns();
    rig.step_time(1'000'000);
    rig.plant_step();
    if (got != 17) {
      std::fprintf(stderr, "cycle %d: %zu frames instead of 17\n", i, got);
      return 1;
    }
    rx_us.push_back(static_cast<double>(t1 - t0) / 1e3);
    tx_us.push_back(static_cast<double>(t2 - t1) / 1e3);

    src[0].data[0] = static_cast<std::uint8_t>(i);
    t0 = tandem::rt::monotonic_ns();
    std::memcpy(dst.data(), src.data(), sizeof(CanFrame) * dst.size());
    sink = sink + dst[static_cast<std::size_t>(i) % dst.size()].data[0];
    t1 = tandem::rt::monotonic_ns();
    base_us.push_back(static_cast<double>(t1 - t0) / 1e3);

    CanFrame f = src[1];
    f.len = 8;
    f.data[3] = static_cast<std::uint8_t>(i * 7);
    t0 = tandem::rt::monotonic_ns();
    sink = sink + frame_bits(f).total();
    t1 = tandem::rt::monotonic_ns();
    bits_ns.push_back(static_cast<double>(t1 - t0));
  }
  (void)sink;
  const Stats rx = stats(rx_us), tx = stats(tx_us), base = stats(base_us), bits = stats(bits_ns),
              wire = stats(wire_us);
  std::printf("bench_can_cycle: %d cycles, 6 CST drives + base + F/T on one lock-step SimBus\n", cycles);
  std::printf("%-28s %10s %10s %10s %14s\n", "phase", "p50", "p99", "max", "p50/baseline");
  std::printf("%-28s %8.2fus %8.2fus %8.2fus %14s\n", "baseline: copy 24 frames", base.p50, base.p99,
              base.max, "1.0");
  std::printf("%-28s %8.2fus %8.2fus %8.2fus %14.1f\n", "receive + decode (17 in)", rx.p50, rx.p99, rx.max,
              rx.p50 / std::max(base.p50, 0.001));
  std::printf("%-28s %8.2fus %8.2fus %8.2fus %14.1f\n", "encode + send (7 out)", tx.p50, tx.p99, tx.max,
              tx.p50 / std::max(base.p50, 0.001));
  std::printf("%-28s %8.2fus %8.2fus %8.2fus %14.1f\n", "SimBus wire, 17 frames", wire.p50, wire.p99,
              wire.max, wire.p50 / std::max(base.p50, 0.001));
  std::printf("%-28s %8.0fns %8.0fns %8.0fns\n", "frame_bits (8-byte frame)", bits.p50, bits.p99, bits.max);
  std::printf("budget (DESIGN.md): receive + decode <= 20 us: p50 %s, encode + send <= 20 us: p50 %s\n",
              rx.p50 <= 20.0 ? "within" : "ABOVE", tx.p50 <= 20.0 ? "within" : "ABOVE");
  return 0;
}
