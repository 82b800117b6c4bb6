// Subscribes to TANDEM_<VEHICLE>_STATE for a while and checks that nothing is
// lost silently: every cycle gap must equal the growth of tandem-rt's ring
// drop counter between the two samples (a drop is counted, never hidden; an
// LCM loss would show as an unexplained gap). With --events, also reports
// tandem-rt's overruns in a window around each event (e.g. killing and
// restarting tandem-side) against its overall overrun rate.
//   side_gap_counter --vehicle romeo --seconds 60 [--events FILE] [--window-ms 500]
//                    [--min-messages N] [--expect-drops]
// Prints RESULT lines; exit 0 when every check holds.
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "apps/side_common/channels.hpp"
#include "tandem/lcmt_state.hpp"

namespace {

struct Sample {
  std::int64_t cycle, stamp_us, ring_dropped, overruns;
};

struct Collector {
  std::vector<Sample> s;
  void on(const lcm::ReceiveBuffer*, const std::string&, const tandem::lcmt_state* m) {
    s.push_back({m->cycle, m->stamp_us, m->ring_dropped, m->overruns});
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"count STATE gaps against tandem-rt's drop counter"};
  std::string vehicle = "romeo";
  double seconds = 10;
  std::string events_file;
  double window_ms = 500;
  long min_messages = 0;
  bool expect_drops = false;
  app.add_option("--vehicle", vehicle);
  app.add_option("--seconds", seconds);
  app.add_option("--events", events_file, "file of CLOCK_REALTIME µs stamps, read at the end");
  app.add_option("--window-ms", window_ms);
  app.add_option("--min-messages", min_messages);
  app.add_flag("--expect-drops", expect_drops,
               "fail unless the ring dropped samples (the outage was long enough)");
  CLI11_PARSE(app, argc, argv);

  lcm::LCM lc{std::string(tandem::apps::kDefaultLcmUrl)};
  if (!lc.good()) {
    std::fprintf(stderr, "side_gap_counter: LCM init failed\n");
    return 1;
  }
  Collector c;
  c.s.reserve(static_cast<std::size_t>(seconds * 1100) + 16);
  lcm::Subscription* sub = lc.subscribe(tandem::apps::channel(vehicle, "STATE"), &Collector::on, &c);
  // LCM queues at most 30 undelivered messages per subscription by default
  // and drops the rest: a 30 ms stall of this process would lose telemetry
  // that tandem-side did publish. A real subscriber must size this too.
  sub->setQueueCapacity(100000);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    lc.handleTimeout(50);
  }
  const auto& s = c.s;
  int rc = 0;
  long gaps = 0, explained = 0, unexplained = 0, missing = 0, disorder = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const std::int64_t d = s[i].cycle - s[i - 1].cycle;
    if (d == 1) {
      continue;
    }
    if (d < 1) {
      ++disorder;
      std::printf("DISORDER cycle %lld after %lld\n", static_cast<long long>(s[i].cycle),
                  static_cast<long long>(s[i - 1].cycle));
      continue;
    }
    ++gaps;
    missing += d - 1;
    const std::int64_t dropped = s[i].ring_dropped - s[i - 1].ring_dropped;
    if (dropped == d - 1) {
      ++explained;
    } else {
      ++unexplained;
      std::printf("UNEXPLAINED gap: cycles %lld -> %lld (%lld missing), ring drops grew by %lld\n",
                  static_cast<long long>(s[i - 1].cycle), static_cast<long long>(s[i].cycle),
                  static_cast<long long>(d - 1), static_cast<long long>(dropped));
    }
  }
  const std::int64_t drops = s.empty() ? 0 : s.back().ring_dropped - s.front().ring_dropped;
  std::printf(
      "RESULT received=%zu gaps=%ld explained_by_ring_drops=%ld unexplained=%ld missing_cycles=%ld "
      "ring_drops=%lld disorder=%ld\n",
      s.size(), gaps, explained, unexplained, missing, static_cast<long long>(drops), disorder);
  if (unexplained != 0 || disorder != 0) {
    std::printf("FAIL: samples lost or reordered without tandem-rt counting them\n");
    rc = 1;
  }
  if (static_cast<long>(s.size()) < min_messages) {
    std::printf("FAIL: received %zu messages, expected at least %ld\n", s.size(), min_messages);
    rc = 1;
  }
  if (expect_drops && drops == 0) {
    std::printf("FAIL: expected the ring to drop samples while tandem-side was down\n");
    rc = 1;
  }

  if (!events_file.empty() && s.size() > 2) {
    const double span_s = static_cast<double>(s.back().stamp_us - s.front().stamp_us) * 1e-6;
    const double rate = static_cast<double>(s.back().overruns - s.front().overruns) / span_s;
    std::printf("RESULT overruns_total=%lld over %.1f s (%.3f /s)\n",
                static_cast<long long>(s.back().overruns - s.front().overruns), span_s, rate);
    std::ifstream f(events_file);
    long long t = 0;
    const auto w = static_cast<std::int64_t>(window_ms * 1000);
    while (f >> t) {
      // Bracket the window with the received samples nearest outside it.
      auto lo = std::find_if(s.rbegin(), s.rend(), [&](const Sample& x) { return x.stamp_us <= t - w; });
      auto hi = std::find_if(s.begin(), s.end(), [&](const Sample& x) { return x.stamp_us >= t + w; });
      if (lo == s.rend() || hi == s.end()) {
        std::printf("FAIL: event at %lld not bracketed by received samples\n", t);
        rc = 1;
        continue;
      }
      const double win_s = static_cast<double>(hi->stamp_us - lo->stamp_us) * 1e-6;
      const std::int64_t n = hi->overruns - lo->overruns;
      // Generous: a side-process event may not add overruns beyond noise,
      // i.e. at most 5 + 5x what the overall rate predicts for the window.
      // One VM stall costs tandem-rt one overrun (missed periods are skipped,
      // not replayed), so 5 is several unrelated stalls inside one window.
      const double allowed = 5.0 + 5.0 * rate * win_s;
      std::printf("RESULT event %lld: %lld overruns in %.2f s around it (allowed %.1f)\n", t,
                  static_cast<long long>(n), win_s, allowed);
      if (static_cast<double>(n) > allowed) {
        std::printf("FAIL: tandem-rt overran around a tandem-side event\n");
        rc = 1;
      }
    }
  }
  return rc;
}
