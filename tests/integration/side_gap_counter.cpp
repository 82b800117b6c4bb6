// Subscribes to TANDEM_<VEHICLE>_STATE for a while and checks that nothing is
// lost silently: every cycle gap must equal the growth of tandem-rt's ring
// drop counter between the two samples (a drop is counted, never hidden; an
// LCM loss would show as an unexplained gap). With --events, also reports
// tandem-rt's overruns in a window around each event (e.g. killing and
// restarting tandem-side) against the overruns of the same run away from
// the events. Every figure is stated against what the host delivered (the
// cycles tandem-rt actually ran, the drops it counted), never against the
// wall time the run took.
//   side_gap_counter --vehicle romeo --seconds 60 [--events FILE] [--window-ms 500]
//                    [--min-received-fraction F] [--expect-drops]
// Prints RESULT lines. Exit 0 when every check holds, 1 when one fails, 77
// when every functional check holds but the host was too noisy to tell
// whether an event caused overruns (printed as "host too noisy: ...").
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "side/channels.hpp"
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
  double min_fraction = 0.5;
  bool expect_drops = false;
  app.add_option("--vehicle", vehicle);
  app.add_option("--seconds", seconds);
  app.add_option("--events", events_file, "file of CLOCK_REALTIME µs stamps, read at the end");
  app.add_option("--window-ms", window_ms);
  app.add_option("--min-received-fraction", min_fraction,
                 "fail unless this fraction of the cycles tandem-rt ran in the window was received");
  app.add_flag("--expect-drops", expect_drops,
               "fail unless the ring dropped samples (the outage was long enough)");
  CLI11_PARSE(app, argc, argv);

  lcm::LCM lc{std::string(tandem::side::kDefaultLcmUrl)};
  if (!lc.good()) {
    std::fprintf(stderr, "side_gap_counter: LCM init failed\n");
    return 1;
  }
  Collector c;
  c.s.reserve(static_cast<std::size_t>(seconds * 1100) + 16);
  lcm::Subscription* sub = lc.subscribe(tandem::side::channel(vehicle, "STATE"), &Collector::on, &c);
  // LCM queues at most 30 undelivered messages per subscription by default
  // and drops the rest: a 30 ms stall of this process would lose telemetry
  // that tandem-side did publish. A real subscriber must size this too.
  sub->setQueueCapacity(100000);
  const auto wall_us = [] {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  };
  const std::int64_t window_start_us = wall_us();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    lc.handleTimeout(50);
  }
  const std::int64_t window_end_us = wall_us();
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
  // The cycles tandem-rt ran while we listened (its cycle counter counts
  // wake-ups, so a VM stall lowers it): each was received or counted dropped.
  const std::int64_t ran = s.empty() ? 0 : s.back().cycle - s.front().cycle + 1;
  std::printf("RESULT cycles_run_in_window=%lld received=%zu ring_drops=%lld\n", static_cast<long long>(ran),
              s.size(), static_cast<long long>(drops));
  if (s.empty() || static_cast<std::int64_t>(s.size()) + drops != ran) {
    std::printf("FAIL: received + dropped != cycles tandem-rt ran\n");
    rc = 1;
  }
  if (static_cast<double>(s.size()) < min_fraction * static_cast<double>(ran)) {
    std::printf("FAIL: received %zu of the %lld cycles tandem-rt ran, expected at least %.0f %%\n", s.size(),
                static_cast<long long>(ran), min_fraction * 100);
    rc = 1;
  }
  // The stream lasted the whole window (a publisher that stopped early would
  // still pass the counts above); 5 s of slack for a stalled host.
  if (s.empty() || s.front().stamp_us > window_start_us + 5'000'000 ||
      s.back().stamp_us < window_end_us - 5'000'000) {
    std::printf("FAIL: the STATE stream did not cover the %.0f s window\n", seconds);
    rc = 1;
  }
  if (expect_drops && drops == 0) {
    std::printf("FAIL: expected the ring to drop samples while tandem-side was down\n");
    rc = 1;
  }

  bool noisy = false;
  if (!events_file.empty() && s.size() > 2) {
    std::vector<long long> events;
    {
      std::ifstream f(events_file);
      long long t = 0;
      while (f >> t) events.push_back(t);
    }
    const auto w = static_cast<std::int64_t>(window_ms * 1000);
    // Event-free means 2 s clear of every event window, so that a regression
    // whose overruns outlast the window is not taken for the host's noise.
    const std::int64_t clear = w + 2'000'000;
    auto near_event = [&](std::int64_t a, std::int64_t b) {
      return std::any_of(events.begin(), events.end(),
                         [&](long long t) { return a <= t + clear && b >= t - clear; });
    };
    // The host's own noise in this run: overruns per second and the most
    // overruns in any event-free window of the same length.
    std::int64_t free_overruns = 0, free_us = 0, worst_free = 0;
    // Windows stretched by a gap in the received samples (> 10 % over) are
    // left out, so that every event-free window is 2w long.
    for (std::size_t i = 0, j = 0; i < s.size(); ++i) {
      while (j < s.size() && s[j].stamp_us < s[i].stamp_us + 2 * w) ++j;
      if (j == s.size()) break;
      if (s[j].stamp_us - s[i].stamp_us <= 2 * w * 11 / 10 && !near_event(s[i].stamp_us, s[j].stamp_us)) {
        worst_free = std::max(worst_free, s[j].overruns - s[i].overruns);
      }
    }
    for (std::size_t i = 1; i < s.size(); ++i) {
      if (!near_event(s[i - 1].stamp_us, s[i].stamp_us)) {
        free_overruns += s[i].overruns - s[i - 1].overruns;
        free_us += s[i].stamp_us - s[i - 1].stamp_us;
      }
    }
    const double rate =
        free_us > 0 ? static_cast<double>(free_overruns) / (static_cast<double>(free_us) * 1e-6) : 0;
    std::printf(
        "RESULT overruns away from the events: %lld in %.1f s (%.3f /s), at most %lld in one %.1f s window\n",
        static_cast<long long>(free_overruns), static_cast<double>(free_us) * 1e-6, rate,
        static_cast<long long>(worst_free), 2 * window_ms / 1000);
    for (const long long t : events) {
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
      // A side-process event may not add overruns beyond noise: at most
      // 5 + 5x what the run's event-free rate predicts for the window. One VM
      // stall costs tandem-rt one overrun (missed periods are skipped, not
      // replayed), so 5 is several unrelated stalls inside one window.
      const double allowed = 5.0 + 5.0 * rate * win_s;
      std::printf("RESULT event %lld: %lld overruns in %.2f s around it (allowed %.1f)\n", t,
                  static_cast<long long>(n), win_s, allowed);
      if (static_cast<double>(n) <= allowed) continue;
      // The worst event-free window, scaled to this window's length (it can
      // be longer: the samples right after a restart may be missing).
      const double noise = static_cast<double>(worst_free) * win_s / (2 * window_ms / 1000) + 5.0;
      if (static_cast<double>(n) <= noise) {
        // No more than the host did on its own elsewhere in this run: the
        // event cannot be told apart from the noise.
        std::printf(
            "host too noisy: %lld overruns around the event at %lld, but up to %lld in an event-free "
            "window of the same run\n",
            static_cast<long long>(n), t, static_cast<long long>(worst_free));
        noisy = true;
      } else {
        std::printf(
            "FAIL: tandem-rt overran around a tandem-side event (%lld, event-free windows at most %lld)\n",
            static_cast<long long>(n), static_cast<long long>(worst_free));
        rc = 1;
      }
    }
  }
  if (rc == 0 && noisy) return 77;
  return rc;
}
