// Latency of telemetry on loopback LCM, two ways, in one run:
//   --mode side      subscribe to TANDEM_<VEHICLE>_STATE (published by a
//                    running tandem-side) and measure receive time - stamp_us
//                    (the cycle's start in tandem-rt): RT push -> shm ring ->
//                    tandem-side poll -> LCM -> this process.
//   --mode loopback  baseline: publish lcmt_state at 1 kHz from a thread of
//                    this process and measure publish -> receive, i.e. LCM
//                    and the kernel alone.
// Prints one JSON object: count, gaps, p50/p99/p99.9/max in µs.
//   lcm_side_latency --mode side|loopback [--vehicle romeo] [--seconds 10]
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "side/channels.hpp"
#include "side/clock.hpp"
#include "tandem/lcmt_state.hpp"

namespace {

using tandem::side::realtime_us;

struct Latencies {
  std::vector<double> us;
  std::int64_t last_cycle = -1;
  long gaps = 0;
  void on(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_state* m) {
    us.push_back(static_cast<double>(realtime_us() - m->stamp_us));
    if (last_cycle >= 0 && m->cycle != last_cycle + 1) {
      ++gaps;
    }
    last_cycle = m->cycle;
  }
};

double pct(std::vector<double>& v, double q) {
  if (v.empty()) {
    return 0.0;
  }
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"LCM telemetry latency"};
  std::string mode = "side";
  std::string vehicle = "romeo";
  double seconds = 10;
  app.add_option("--mode", mode)->check(CLI::IsMember({"side", "loopback"}));
  app.add_option("--vehicle", vehicle);
  app.add_option("--seconds", seconds);
  CLI11_PARSE(app, argc, argv);

  const std::string ch = mode == "side" ? tandem::side::channel(vehicle, "STATE") : "TANDEM_BENCH_LOOPBACK";
  lcm::LCM rx{std::string(tandem::side::kDefaultLcmUrl)};
  if (!rx.good()) {
    std::fprintf(stderr, "lcm_side_latency: LCM init failed\n");
    return 1;
  }
  Latencies lat;
  lat.us.reserve(static_cast<std::size_t>(seconds * 1100));
  rx.subscribe(ch, &Latencies::on, &lat)->setQueueCapacity(100000);

  std::atomic<bool> stop{false};
  std::thread pub;
  if (mode == "loopback") {
    pub = std::thread([&] {
      lcm::LCM tx{std::string(tandem::side::kDefaultLcmUrl)};
      tandem::lcmt_state s{};
      s.vehicle = vehicle;
      s.num_joints = 9;  // the size tandem-side publishes for a 9-joint vehicle
      for (auto* v : {&s.q_rad, &s.dq_rad_s, &s.tau_cmd_Nm, &s.tau_meas_Nm}) v->assign(9, 0.0);
      auto next = std::chrono::steady_clock::now();
      while (!stop.load()) {
        ++s.cycle;
        s.stamp_us = realtime_us();
        tx.publish(ch, &s);
        next += std::chrono::milliseconds(1);
        std::this_thread::sleep_until(next);
      }
    });
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    rx.handleTimeout(20);
  }
  stop.store(true);
  if (pub.joinable()) {
    pub.join();
  }
  const std::size_t n = lat.us.size();
  std::printf(
      "{\"mode\": \"%s\", \"count\": %zu, \"gaps\": %ld, \"p50_us\": %.1f, \"p99_us\": %.1f, \"p999_us\": "
      "%.1f, "
      "\"max_us\": %.1f}\n",
      mode.c_str(), n, lat.gaps, pct(lat.us, 0.5), pct(lat.us, 0.99), pct(lat.us, 0.999), pct(lat.us, 1.0));
  return n > 0 ? 0 : 1;
}
