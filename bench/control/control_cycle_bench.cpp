// bench-control: the whole compute of one 1 kHz cycle of a vehicle (romeo, 9 DOF, by default),
// as tandem-rt runs it (ControlLoop::cycle: receive + decode the feedback
// frames of the vehicle file's three buses -> state -> dynamics -> law -> limits -> encode + send the command
// frames -> telemetry push, gains poll, heartbeat), against the
// operational-space dynamics bundle alone, in the same run and on the same
// states: bench-dynamics' 64 random states (seed 5), clamped into the
// vehicle's joint limits, set in the MuJoCo plant behind the simulated
// drives before each cycle.
//
// Each measured step runs the cycle twice: over the simulated buses (the
// frames it receives kept), then once more on those frames from memory with
// what it sends swallowed (ReplayPort): the second is the controller's own
// compute, decode to encode, which the target is about; the first adds
// SimBus's transport (its wire model on the wall clock), which a vehicle
// replaces by SocketCAN's.
//
// Both are CPU time of this thread (CLOCK_THREAD_CPUTIME_ID), so a vCPU the
// host holds does not count: a cycle is one sample (the clock pair's own cost
// is measured in the same run and subtracted from the compute median for the
// target's ratio); the bundle is timed over its 64 states per sample. The simulated drives answer on a thread
// of their own between cycles, untimed (the loop counts this thread's allocations). Target (issue 14): cycle
// compute median <= 2x the bundle median, and no allocation in the cycles.
//
// Usage: bench-control [--cycles N] [--vehicle FILE] [--scene FILE] [--json FILE]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dynamics/op_space.hpp"
#include "dynamics/workspace.hpp"
#include "ipc/shm_layout.hpp"
#include "robot/can_robot_bus.hpp"
#include "robot/control_loop.hpp"
#include "robot/wbc_controller.hpp"
#include "rt/periodic_clock.hpp"
#include "rt/shm_region.hpp"
#include "scene/scene_file.hpp"
#include "schema/config_error.hpp"
#include "sim/vehicle/sim_vehicle.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace {

using namespace tandem;

std::int64_t cpu_ns() noexcept {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000LL + t.tv_nsec;
}

void nap_us(long us) {
  const timespec t{0, us * 1000};
  ::clock_nanosleep(CLOCK_MONOTONIC, 0, &t, nullptr);
}

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "%x", v);
  return b;
}

struct Stats {
  double p50 = 0, p99 = 0, max = 0;
};
Stats stats_of(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[v.size() * 99 / 100], v.back()};
}

/// bench-dynamics' states: q = 1.5 u, q̇ = u, u uniform in [-1, 1], seed 5.
struct BenchStates {
  std::vector<Eigen::VectorXd> q, qd;
};
BenchStates bench_states(int n, int count) {
  BenchStates s;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(n), qd(n);
    for (int i = 0; i < n; ++i) {
      q[i] = 1.5 * u(rng);
      qd[i] = u(rng);
      (void)u(rng);  // bench-dynamics draws q̈ too: same sequence, same states
    }
    s.q.push_back(q);
    s.qd.push_back(qd);
  }
  return s;
}

/// Runs the simulated drives until the cycle's SYNC is answered and the
/// answers have had `wire_us` to cross the buses. False if no answer came.
bool serve_cycle(sim::SimVehicle& sim, long wire_us) {
  const std::int64_t give_up = rt::monotonic_ns() + 50'000'000;
  std::int64_t answered_at = 0;
  for (;;) {
    const std::int64_t now = rt::monotonic_ns();
    if (sim.serve(now) && answered_at == 0) answered_at = now;
    if (answered_at != 0 && now - answered_at >= wire_us * 1000) return true;
    if (answered_at == 0 && now > give_up) return false;
    nap_us(20);
  }
}

/// A controller port that either passes through to the simulated bus
/// (live: the frames it delivers are kept) or replays the frames kept at
/// the last live cycle and swallows what is sent (replay): a cycle in
/// replay mode does the controller's whole decode, law and encode on real
/// feedback without the simulated bus's wire model (SimBus delivers frames
/// after their bit time on the wall clock, and moving them is its cost, not
/// the controller's). Fixed storage: no allocation on the cycle.
class ReplayPort final : public drivers::CanBus {
 public:
  explicit ReplayPort(drivers::OpenedBus live) : live_(std::move(live)) {}
  void set_replay(bool on) noexcept {
    replay_ = on;
    next_ = 0;
    if (!on) kept_ = 0;  // a live cycle keeps its own frames
  }
  [[nodiscard]] drivers::CanStatus send(std::span<const drivers::CanFrame> frames,
                                        std::size_t& sent) noexcept override {
    if (!replay_) return live_.port->send(frames, sent);
    sent = frames.size();
    return drivers::CanStatus::kOk;
  }
  [[nodiscard]] drivers::CanStatus receive(std::span<drivers::CanFrame> out,
                                           std::size_t& received) noexcept override {
    if (replay_) {
      received = std::min(out.size(), kept_ - next_);
      std::copy_n(frames_.begin() + static_cast<std::ptrdiff_t>(next_), received, out.begin());
      next_ += received;
      return drivers::CanStatus::kOk;
    }
    const drivers::CanStatus st = live_.port->receive(out, received);
    const std::size_t keep = std::min(received, frames_.size() - kept_);
    std::copy_n(out.begin(), keep, frames_.begin() + static_cast<std::ptrdiff_t>(kept_));
    kept_ += keep;
    return st;
  }
  [[nodiscard]] drivers::BusHealth health() const noexcept override { return live_.port->health(); }

 private:
  drivers::OpenedBus live_;
  std::array<drivers::CanFrame, 256> frames_{};
  std::size_t kept_ = 0, next_ = 0;
  bool replay_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  int cycles = 3000;
  std::string vehicle_path = std::string(TANDEM_SOURCE_DIR) + "/config/vehicles/romeo.toml";
  std::string scene_path = std::string(TANDEM_SOURCE_DIR) + "/config/scenes/whiteboard.toml";
  std::string json_path;
  long wire_us = 1500;
  CLI::App app{"bench-control: CPU time of one whole control cycle against the dynamics bundle"};
  app.add_option("--cycles", cycles, "measured cycles")
      ->check(CLI::Range(100, 1'000'000))
      ->capture_default_str();
  app.add_option("--vehicle", vehicle_path, "vehicle file")->capture_default_str();
  app.add_option("--scene", scene_path, "scene file (the task the controller runs)")->capture_default_str();
  app.add_option("--wire-us", wire_us, "wall time the feedback frames get to cross the buses")
      ->check(CLI::Range(200, 20'000))
      ->capture_default_str();
  app.add_option("--json", json_path, "write the figures as JSON");
  CLI11_PARSE(app, argc, argv);

  try {
    vehicle::VehicleConfig vehicle = vehicle::load_vehicle(vehicle_path);
    drivers::BusLayout layout = vehicle::load_vehicle_can(vehicle);
    vehicle::set_instance_name(vehicle, layout, "bench" + std::to_string(::getpid()));
    const scene::SceneFile scene = scene::load_scene(scene_path);
    sim::SimVehicle sim(vehicle, layout, scene, sim::SimOptions{});

    rt::ShmRegion tele_shm =
        rt::ShmRegion::create(shm::telemetry_shm_name(vehicle.name), shm::kTelemetryLayout);
    rt::ShmRegion gains_shm = rt::ShmRegion::create(shm::gains_shm_name(vehicle.name), shm::kGainsLayout);
    auto* telemetry = tele_shm.construct<shm::TelemetryRegion>();
    telemetry->timing.init();
    auto* gains = gains_shm.construct<shm::GainsRegion>();
    gains->mailbox.write(shm::GainsMessage{0, vehicle.gains});
    tele_shm.publish();
    gains_shm.publish();

    std::vector<ReplayPort*> ports;  // owned by the bus
    robot::CanRobotBus bus(layout, vehicle.rt.feedback_timeout_cycles(),
                           [&](const drivers::BusLayout& l, const drivers::BusConfig& b) {
                             auto port = std::make_unique<ReplayPort>(drivers::open_controller_bus(l, b));
                             ports.push_back(port.get());
                             return drivers::OpenedBus{nullptr, std::move(port)};
                           });
    const auto set_replay = [&](bool on) {
      for (ReplayPort* p : ports) p->set_replay(on);
    };
    robot::WbcController wbc(vehicle, scene);
    robot::ControlLoop loop(vehicle, bus, wbc, *telemetry, *gains, tele_shm);
    const dynamics::Model& model = wbc.model();
    const int n = model.n;
    BenchStates states = bench_states(n, 64);
    // A state beyond a hard limit sends the loop to its safe state (no law
    // runs): the draws are clamped to 90 % of each joint's range and half its
    // speed limit, for the cycle and the bundle alike.
    for (std::size_t k = 0; k < states.q.size(); ++k) {
      for (int i = 0; i < n; ++i) {
        const std::size_t j = static_cast<std::size_t>(i);
        const double lo = vehicle.limits.q_min[j], hi = vehicle.limits.q_max[j];
        if (std::isfinite(lo) && std::isfinite(hi)) {
          const double m = 0.05 * (hi - lo);
          states.q[k][i] = std::clamp(states.q[k][i], lo + m, hi - m);
        }
        const double v = 0.5 * vehicle.limits.dq_max[j];
        states.qd[k][i] = std::clamp(states.qd[k][i], -v, v);
      }
    }
    // The plant's joints by name (its scene may order or add joints differently).
    sim::Plant& plant = sim.plant();
    std::vector<Eigen::Index> plant_index(static_cast<std::size_t>(n), -1);
    for (int i = 0; i < n; ++i) {
      const std::string& name = model.joint_names[static_cast<std::size_t>(i)];
      const auto& names = plant.joint_names();
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) throw std::runtime_error("the plant has no joint " + name);
      plant_index[static_cast<std::size_t>(i)] = it - names.begin();
    }

    // The simulated drives run on their own thread: the loop's RT guard
    // counts every allocation of the thread that cycles, and the plant
    // allocates. Free-running while start() waits on SDO answers, then
    // paced: one SYNC answered per request, with the plant set to the
    // requested bench state first (-1: leave it where it is).
    std::atomic<bool> quit{false}, paced{false};
    std::atomic<std::uint64_t> requested{0}, served{0};
    std::atomic<int> state_k{-1};
    std::atomic<bool> enabled{false}, answering{true};
    std::thread drives([&] {
      std::uint64_t done = 0;
      while (!quit.load()) {
        if (!paced.load()) {
          (void)sim.serve(rt::monotonic_ns());
          nap_us(20);
          continue;
        }
        const std::uint64_t r = requested.load(std::memory_order_acquire);
        if (r == done) {
          nap_us(10);
          continue;
        }
        const int k = state_k.load();
        if (k >= 0) {
          Eigen::VectorXd q = plant.q(), qd = plant.qd();
          for (int i = 0; i < n; ++i) {
            q[plant_index[static_cast<std::size_t>(i)]] = states.q[static_cast<std::size_t>(k)][i];
            qd[plant_index[static_cast<std::size_t>(i)]] = states.qd[static_cast<std::size_t>(k)][i];
          }
          plant.set_state(q, qd);
        }
        if (!serve_cycle(sim, wire_us)) {
          answering = false;
          std::fprintf(stderr, "bench-control: no SYNC answer (request %llu, %llu SYNC rounds so far)\n",
                       static_cast<unsigned long long>(r),
                       static_cast<unsigned long long>(sim.report().syncs));
        }
        enabled = sim.report().first_enabled_s >= 0.0;
        done = r;
        served.store(r, std::memory_order_release);
      }
    });
    struct Join {
      std::atomic<bool>& quit;
      std::thread& t;
      ~Join() {
        quit = true;
        t.join();
      }
    } join{quit, drives};
    bus.start(
        static_cast<std::uint32_t>(vehicle.rt.period_ns / 1000));  // SDO start-up configuration, NMT start
    paced = true;
    const auto serve = [&](int k) {  // no allocation on this thread
      state_k.store(k);
      const std::uint64_t r = requested.fetch_add(1, std::memory_order_acq_rel) + 1;
      while (served.load(std::memory_order_acquire) != r) nap_us(10);
      return answering.load();
    };

    // Everything this thread needs is allocated before begin(): from there
    // on the loop counts this thread's allocations (and faults on one).
    std::vector<double> cycle_us, compute_us, bundle_us, clock_us;
    cycle_us.reserve(static_cast<std::size_t>(cycles));
    compute_us.reserve(static_cast<std::size_t>(cycles));
    // The loop's own phase split of each measured cycle (wall time: this
    // thread is not preempted often enough to move a median).
    constexpr rt::Phase kSplit[] = {rt::Phase::kReceive, rt::Phase::kDynamics, rt::Phase::kControl,
                                    rt::Phase::kSend, rt::Phase::kIpc};
    std::array<std::vector<double>, std::size(kSplit)> phase_us, compute_phase_us;
    for (auto& v : phase_us) v.reserve(static_cast<std::size_t>(cycles));
    for (auto& v : compute_phase_us) v.reserve(static_cast<std::size_t>(cycles));
    bundle_us.reserve(static_cast<std::size_t>(cycles / 16 + 1));
    clock_us.reserve(bundle_us.capacity());
    dynamics::Workspace ws(model);
    const dynamics::OpFrame& ee = wbc.law_config().ee;
    loop.begin();
    std::uint64_t cycle = 0;
    std::uint32_t ended_faults = 0;
    const auto one_cycle = [&]() -> std::int64_t {
      rt::Tick tick;
      tick.cycle = cycle++;
      tick.deadline_ns = tick.wake_ns = rt::monotonic_ns();
      const std::int64_t c0 = cpu_ns();
      const bool go_on = loop.cycle(tick);
      const std::int64_t c1 = cpu_ns();
      if (!go_on || loop.faults() != 0) ended_faults = loop.faults() | 1U << 31;
      shm::TelemetrySample x;
      while (telemetry->ring.pop(x)) {
      }  // the side process's part, untimed
      return c1 - c0;
    };
    const auto fail_if_faulted = [&](const char* when) {
      if (ended_faults != 0)
        throw std::runtime_error(std::string(when) + ": the loop latched fault bits 0x" + hex(loop.faults()) +
                                 " at cycle " + std::to_string(cycle) + ": the law stopped running");
    };
    // Warm-up: the drives come up (CiA 402 enable sequence over the PDOs).
    int warm = 0;
    while (!enabled.load() || warm < 200) {
      (void)one_cycle();
      fail_if_faulted("warm-up");
      if (!serve(-1)) throw std::runtime_error("the simulated drives stopped answering");
      if (++warm > 5000) throw std::runtime_error("the drives did not come up in 5000 cycles");
    }

    const robot::CanIoStats io0 = bus.stats();
    const std::uint64_t alloc0 = loop.rt_counts().allocations;
    // Cycle i reads the answer to cycle i-1's SYNC: the plant set to bench
    // state i mod 64, stepped one period with the command of cycle i-1.
    (void)one_cycle();
    if (!serve(0)) throw std::runtime_error("the simulated drives stopped answering");
    // Each measured step: a live cycle over the simulated buses (its frames
    // kept), then the same cycle's compute on those frames from memory.
    for (int i = 0; i < cycles; ++i) {
      set_replay(false);
      cycle_us.push_back(static_cast<double>(one_cycle()) * 1e-3);
      fail_if_faulted("measured cycles");
      for (std::size_t p = 0; p < std::size(kSplit); ++p)
        phase_us[p].push_back(loop.last_phase_ns()[static_cast<std::size_t>(kSplit[p])] * 1e-3);
      set_replay(true);
      compute_us.push_back(static_cast<double>(one_cycle()) * 1e-3);
      fail_if_faulted("measured cycles (frames from memory)");
      for (std::size_t p = 0; p < std::size(kSplit); ++p)
        compute_phase_us[p].push_back(loop.last_phase_ns()[static_cast<std::size_t>(kSplit[p])] * 1e-3);
      set_replay(false);
      const std::size_t k = static_cast<std::size_t>(i + 1) % states.q.size();
      if (!serve(static_cast<int>(k))) throw std::runtime_error("the simulated drives stopped answering");
      if (i % 16 == 0) {  // the bundle over the 64 states, interleaved with the cycles
        const std::int64_t b0 = cpu_ns();
        for (std::size_t s = 0; s < states.q.size(); ++s)
          (void)dynamics::operational_space(model, ws, ee, states.q[s], states.qd[s], dynamics::Task::kPose);
        const std::int64_t b1 = cpu_ns();
        bundle_us.push_back(static_cast<double>(b1 - b0) * 1e-3 / static_cast<double>(states.q.size()));
        const std::int64_t k0 = cpu_ns();
        const std::int64_t k1 = cpu_ns();
        clock_us.push_back(static_cast<double>(k1 - k0) * 1e-3);
      }
    }
    const robot::CanIoStats io1 = bus.stats();
    const std::uint64_t allocations = loop.rt_counts().allocations - alloc0;
    loop.request_stop();
    for (int i = 0; i < robot::ControlLoop::kSafeCycles + 1; ++i) {
      rt::Tick tick;
      tick.cycle = cycle++;
      tick.deadline_ns = tick.wake_ns = rt::monotonic_ns();
      if (!loop.cycle(tick)) break;
      (void)serve(-1);
    }
    loop.finish();

    const double measured = static_cast<double>(io1.cycles - io0.cycles);  // live and from memory
    const double rx_per = static_cast<double>(io1.frames_rx - io0.frames_rx) / measured;
    const double tx_per = static_cast<double>(io1.frames_tx - io0.frames_tx) / measured;
    const std::uint64_t incomplete = io1.incomplete_cycles - io0.incomplete_cycles;
    const Stats c = stats_of(cycle_us), m = stats_of(compute_us), b = stats_of(bundle_us),
                k = stats_of(clock_us);
    const double live_ratio = b.p50 > 0 ? c.p50 / b.p50 : 0.0;
    // The target's ratio: the controller's compute, net of the thread-CPU
    // clock pair each cycle sample contains (measured in the same run; the
    // bundle's samples spread it over 64 states).
    const double compute_net_us = m.p50 - k.p50;
    const double ratio = b.p50 > 0 ? compute_net_us / b.p50 : 0.0;
    const bool ratio_ok = ratio > 0 && ratio <= 2.0;
    std::printf("bench-control: %s (%d DOF), scene %s, %d cycles, CPU time of this thread\n",
                vehicle.name.c_str(), n, scene.name.c_str(), cycles);
    std::printf("  frames per cycle: %.2f received, %.2f sent; %llu cycles with some feedback missing\n",
                rx_per, tx_per, static_cast<unsigned long long>(incomplete));
    std::printf("%-44s %9s %9s %9s %8s\n", "", "p50", "p99", "max", "ratio");
    std::printf("%-44s %7.2fus %7.2fus %7.2fus %8s\n", "baseline: dynamics bundle (64 states/sample)", b.p50,
                b.p99, b.max, "1.00");
    std::printf("%-44s %7.2fus %7.2fus %7.2fus %8.2f\n", "cycle compute, frames from memory", m.p50, m.p99,
                m.max, b.p50 > 0 ? m.p50 / b.p50 : 0.0);
    std::printf("%-44s %7.2fus %9s %9s %8.2f\n", "  the same net of the clock pair (target)", compute_net_us,
                "", "", ratio);
    std::printf("%-44s %7.2fus %7.2fus %7.2fus %8.2f\n", "whole cycle over the simulated buses", c.p50, c.p99,
                c.max, live_ratio);
    std::printf("%-44s %7.2fus %7.2fus %7.2fus\n", "thread CPU clock pair (in each cycle sample)", k.p50,
                k.p99, k.max);
    nlohmann::json phases_json = nlohmann::json::object(), compute_phases_json = nlohmann::json::object();
    const auto split = [&](const char* title, const auto& samples, nlohmann::json& out) {
      std::printf("  %s (the loop's own split, wall time):\n", title);
      for (std::size_t p = 0; p < std::size(kSplit); ++p) {
        const Stats ps = stats_of(samples[p]);
        const std::string name(rt::phase_name(kSplit[p]));
        std::printf("    %-40s %7.2fus %7.2fus %7.2fus %8.2f\n", name.c_str(), ps.p50, ps.p99, ps.max,
                    b.p50 > 0 ? ps.p50 / b.p50 : 0.0);
        out[name] = {{"p50", ps.p50}, {"p99", ps.p99}};
      }
    };
    split("phases of the cycle compute, frames from memory", compute_phase_us, compute_phases_json);
    split("phases of the whole cycle over the simulated buses", phase_us, phases_json);
    std::printf("  allocations in the measured cycles: %llu\n", static_cast<unsigned long long>(allocations));
    std::printf("  target (issue 14): cycle compute p50 (net) <= 2x bundle p50: %s; 0 allocations: %s\n",
                ratio_ok ? "met" : "MISSED", allocations == 0 ? "met" : "MISSED");
    if (!json_path.empty()) {
      nlohmann::json j{{"vehicle", vehicle.name},
                       {"dof", n},
                       {"scene", scene.name},
                       {"cycles", cycles},
                       {"frames_rx_per_cycle", rx_per},
                       {"frames_tx_per_cycle", tx_per},
                       {"incomplete_cycles", incomplete},
                       {"cycle_us", {{"p50", c.p50}, {"p99", c.p99}, {"max", c.max}}},
                       {"compute_us", {{"p50", m.p50}, {"p99", m.p99}, {"max", m.max}}},
                       {"bundle_us", {{"p50", b.p50}, {"p99", b.p99}, {"max", b.max}}},
                       {"clock_pair_us", {{"p50", k.p50}, {"p99", k.p99}}},
                       {"phases_us", phases_json},
                       {"compute_phases_us", compute_phases_json},
                       {"cycle_over_bundle", live_ratio},
                       {"compute_net_us", compute_net_us},
                       {"compute_over_bundle", ratio},
                       {"allocations", allocations},
                       {"targets_met", ratio_ok && allocations == 0}};
      std::ofstream(json_path) << j.dump(2) << "\n";
    }
    return static_cast<double>(incomplete) * 100 > measured ? 3 : 0;
  } catch (const schema::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench-control: " << e.what() << "\n";
    return 1;
  }
}
