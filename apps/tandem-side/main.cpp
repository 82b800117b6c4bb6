// tandem-side: the non-RT side process of one vehicle. Attaches to
// tandem-rt's shared memory, publishes TANDEM_<VEHICLE>_STATE / _TIMING /
// _FAULT over LCM and answers _GAINS requests (validated, authenticated,
// acked with the cycle they took effect). It may be stopped and restarted at
// any time; tandem-rt never waits for it.
//   tandem-side --vehicle-file config/vehicles/romeo.toml [--lcm-url URL]
//               [--decimation N] [--gains-key FILE | --allow-unsigned-gains]
//               [--seq-file FILE] [--duration-s S] [--exit-with-rt] [--team-peer NAME ...]
// When tandem-rt goes away it waits (--attach-wait-s) for the next one.
// Exit: 0 on SIGINT/SIGTERM or after --duration-s, 1 on setup errors (or no
// tandem-rt within the wait), 4 when tandem-rt goes away (with --exit-with-rt),
// 5 when another tandem-side already serves the vehicle (two would both
// write the gains mailbox, whose seqlock has one writer).
#include <poll.h>
#include <sys/resource.h>
#include <lcm/lcm-cpp.hpp>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "error/error.hpp"
#include "gains/auth.hpp"
#include "rt/instance_lock.hpp"
#include "schema/config_error.hpp"
#include "side/channels.hpp"
#include "side/clock.hpp"
#include "side/shm_rt_link.hpp"
#include "side/side_core.hpp"
#include "vehicle/vehicle_config.hpp"

namespace {

using namespace tandem;

std::atomic<bool> g_stop{false};

void on_signal(int) {
  g_stop.store(true);
}

std::int64_t cpu_us() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1'000'000LL + ru.ru_utime.tv_usec + ru.ru_stime.tv_usec;
}

struct GainsHandler {
  side::SideCore* core = nullptr;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    core->on_gains(rbuf->data, rbuf->data_size, side::realtime_us(), side::monotonic_us());
  }
  void on_peer_fault(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    core->on_peer_fault(rbuf->data, rbuf->data_size);
  }
  void on_team(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    core->on_team(rbuf->data, rbuf->data_size, side::realtime_us(), side::monotonic_us());
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tandem-side: LCM telemetry and gains for one vehicle"};
  std::string vehicle_file;
  std::string name;
  std::string url;
  int decimation = 0;
  std::string key_file;
  std::string seq_file;
  bool allow_unsigned = false;
  bool exit_with_rt = false;
  double duration_s = 0.0;
  double attach_wait_s = 10.0;
  std::vector<std::string> team_peers;
  app.add_option("--vehicle-file,-c", vehicle_file, "the vehicle file tandem-rt runs (name, [lcm], [gains])")
      ->required();
  app.add_option("--name", name, "the name tandem-rt --name runs the vehicle under");
  app.add_option("--lcm-url", url, "LCM URL (default: [lcm] url of the vehicle file)");
  app.add_option("--decimation", decimation, "publish every N-th cycle (default: [lcm] telemetry_decimation)")
      ->check(CLI::Range(1, 1000));
  app.add_option(
      "--gains-key", key_file,
      "the vehicle's gains key file (default ~/.config/tandem/keys/<name>.key; tandem-gains keygen)");
  app.add_flag("--allow-unsigned-gains", allow_unsigned, "LAB BENCH ONLY: accept unsigned gains requests");
  app.add_option("--seq-file", seq_file,
                 "where the last accepted sequence number is kept (default: <gains-key>.seq)");
  app.add_option("--duration-s", duration_s, "stop after this many seconds (0: run until signalled)");
  app.add_option("--attach-wait-s", attach_wait_s, "how long to wait for tandem-rt's shared memory")
      ->capture_default_str();
  app.add_option("--team-peer", team_peers,
                 "another vehicle of this one's team (its name as it runs): a fault it publishes on "
                 "TANDEM_<PEER>_FAULT stops this vehicle too (repeat for each)");
  app.add_flag("--exit-with-rt", exit_with_rt,
               "exit (code 4) when tandem-rt goes away instead of waiting for it");
  CLI11_PARSE(app, argc, argv);

  try {
    vehicle::VehicleConfig vehicle = vehicle::load_vehicle(vehicle_file);
    const std::string member = vehicle.name;  // the name a team file knows it by
    if (!name.empty()) vehicle::set_instance_name(vehicle, name);
    std::optional<rt::InstanceLock> instance;  // held for the life of the process
    try {
      instance.emplace("side-" + vehicle.name);
    } catch (const Error& e) {
      std::fprintf(stderr, "tandem-side: another tandem-side serves %s: %s\n", vehicle.name.c_str(),
                   e.what());
      return 5;
    }
    side::SideConfig cfg;
    cfg.vehicle = vehicle.name;
    cfg.decimation = decimation > 0 ? decimation : vehicle.lcm.telemetry_decimation;
    cfg.team_peers = team_peers;
    if (url.empty()) {
      url = vehicle.lcm.url;
    }
    gains::GainsGateConfig gc;
    gc.vehicle = vehicle.name;
    gc.allow_unsigned = allow_unsigned;
    if (key_file.empty() && !allow_unsigned) {
      key_file = side::default_gains_key_path(vehicle.name);  // gains::read_gains_key names it if missing
    }
    if (!key_file.empty()) {
      gc.key = gains::read_gains_key(key_file);
    }
    if (seq_file.empty()) {
      seq_file = !key_file.empty() ? key_file + ".seq" : "/tmp/tandem-" + vehicle.name + "-gains.seq";
    }
    if (allow_unsigned) {
      std::fprintf(stderr, "tandem-side: %s\n",
                   gains::GainsGate(gc, gains::SequenceStore(seq_file)).warning().c_str());
    }

    lcm::LCM lcm(url);
    if (!lcm.good()) {
      throw schema::ConfigError("LCM: cannot open " + url + " (no multicast route? run scripts/lcm-route)");
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const std::int64_t start = side::monotonic_us();
    const auto out_of_time = [&](std::int64_t now) {
      return duration_s > 0.0 && static_cast<double>(now - start) > duration_s * 1e6;
    };

    // One pass per tandem-rt lifetime: when it goes away, wait for the next.
    while (!g_stop.load() && !out_of_time(side::monotonic_us())) {
      std::unique_ptr<side::RtLink> rt = side::attach_rt(vehicle.name, vehicle.gains, attach_wait_s, &g_stop);
      // Team tasks (tandem-team) are authenticated with the same key, their
      // sequence numbers kept apart.
      side::TeamGateConfig tc;
      tc.vehicle = vehicle.name;
      tc.member = member;
      tc.key = gc.key;
      tc.allow_unsigned = allow_unsigned;
      side::SideCore core(cfg, *rt, lcm, gains::GainsGate(gc, gains::SequenceStore(seq_file)),
                          side::TeamGate(tc, gains::SequenceStore(seq_file + ".team")));
      GainsHandler handler{&core};
      lcm::Subscription* sub =
          lcm.subscribe(side::channel(vehicle.name, "GAINS"), &GainsHandler::on, &handler);
      lcm::Subscription* team_sub =
          lcm.subscribe(side::channel(vehicle.name, "TEAM"), &GainsHandler::on_team, &handler);
      std::vector<lcm::Subscription*> peer_subs;
      for (const std::string& peer : team_peers)
        peer_subs.push_back(
            lcm.subscribe(side::channel(peer, "FAULT"), &GainsHandler::on_peer_fault, &handler));
      std::fprintf(stderr, "tandem-side: %s attached, publishing on %s (decimation %d)\n",
                   vehicle.name.c_str(), url.c_str(), cfg.decimation);

      std::int64_t cpu_mark = cpu_us();
      std::int64_t wall_mark = side::monotonic_us();
      pollfd pfd{lcm.getFileno(), POLLIN, 0};
      bool rt_gone = false;
      while (!g_stop.load() && !rt_gone) {
        // 1 ms poll: the ring holds 4 s of samples, so this bounds the
        // telemetry latency without spinning a core.
        if (::poll(&pfd, 1, 1) > 0 && (pfd.revents & POLLIN) != 0) {
          lcm.handle();
        }
        const std::int64_t now_mono = side::monotonic_us();
        core.step(side::realtime_us(), now_mono);
        if (now_mono - wall_mark >= 1'000'000) {
          const std::int64_t cpu = cpu_us();
          core.set_cpu_percent(static_cast<float>(100.0 * static_cast<double>(cpu - cpu_mark) /
                                                  static_cast<double>(now_mono - wall_mark)));
          cpu_mark = cpu;
          wall_mark = now_mono;
          rt_gone = !rt->rt_alive();
        }
        if (out_of_time(now_mono)) {
          break;
        }
      }
      // tandem-rt gone: what is left in the ring, all of it (the fault and
      // the safe stop are its last seconds), paced like any backlog:
      // max_per_step per ms. Stopped ourselves while it runs: one last step
      // (the ring would refill as fast as it drains).
      if (rt_gone) {
        for (int ms = 0; ms < 20'000 && core.step(side::realtime_us(), side::monotonic_us()) > 0; ++ms) {
          if (::poll(&pfd, 1, 1) > 0 && (pfd.revents & POLLIN) != 0) lcm.handle();
        }
        core.publish_last();
      } else {
        (void)core.step(side::realtime_us(), side::monotonic_us());
      }
      lcm.unsubscribe(sub);
      lcm.unsubscribe(team_sub);
      for (lcm::Subscription* p : peer_subs) lcm.unsubscribe(p);
      if (!core.team_stop_cause().empty())
        std::fprintf(stderr, "tandem-side: %s: stopped with the team: %s\n", vehicle.name.c_str(),
                     core.team_stop_cause().c_str());
      const side::SideCounters& c = core.counters();
      std::fprintf(stderr,
                   "tandem-side: published %lld states, %lld lcm errors, gains %lld accepted / %lld rejected "
                   "(%lld auth)\n",
                   static_cast<long long>(c.published), static_cast<long long>(c.lcm_errors),
                   static_cast<long long>(c.gains_accepted), static_cast<long long>(c.gains_rejected),
                   static_cast<long long>(c.gains_auth_failed));
      if (rt_gone) {
        std::fprintf(stderr, "tandem-side: tandem-rt of %s is gone\n", vehicle.name.c_str());
        if (exit_with_rt) {
          return 4;
        }
      } else {
        break;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    if (g_stop.load()) {  // SIGINT/SIGTERM while waiting for tandem-rt: as asked
      std::fprintf(stderr, "tandem-side: stopped while waiting for tandem-rt (%s)\n", e.what());
      return 0;
    }
    std::fprintf(stderr, "tandem-side: %s\n", e.what());
    return 1;
  }
}
