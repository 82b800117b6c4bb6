#include "apps/tandem-canbus/commands.hpp"

#include <unistd.h>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>
#include <stdexcept>
#include <string>

#include "drivers/can/candump.hpp"
#include "drivers/can/frame_names.hpp"
#include "drivers/can/sim_bus.hpp"
#include "rt/periodic_clock.hpp"
#include "schema/config_error.hpp"
#include "vehicle/vehicle_can.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::apps::canbus {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}
void install_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

void sleep_us(long us) {
  timespec t{us / 1'000'000, (us % 1'000'000) * 1000};
  nanosleep(&t, nullptr);
}

std::uint32_t parse_id(const std::string& text, const char* option) {
  char* end = nullptr;
  const unsigned long v = std::strtoul(text.c_str(), &end, 0);
  if (text.empty() || *end != '\0' || v > 0x1FFFFFFFUL) {
    throw std::runtime_error(std::string(option) + ": not a CAN id: '" + text +
                             "' (0..0x1FFFFFFF, e.g. 0x181)");
  }
  return static_cast<std::uint32_t>(v);
}

}  // namespace

int cmd_load(const std::string& vehicle_file) {
  drivers::BusLayout layout;
  try {
    const vehicle::VehicleConfig v = vehicle::load_vehicle(vehicle_file);
    layout = vehicle::load_vehicle_can(v);
  } catch (const schema::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  const auto loads = drivers::compute_bus_load(layout);
  std::printf("%s: %zu buses, %zu nodes, %.0f Hz cycle\n", vehicle_file.c_str(), layout.buses.size(),
              layout.nodes.size(), layout.cycle_hz);
  std::fputs(drivers::format_load_table(loads).c_str(), stdout);
  if (!drivers::all_within_limits(loads)) {
    std::printf("REFUSED: worst-case load above the limit on at least one bus\n");
    return 1;
  }
  std::printf("PASS: every bus within its load limit\n");
  return 0;
}

int cmd_dump(const std::string& bus_name, std::int64_t count, double seconds,
             const std::string& vehicle_file) {
  std::optional<drivers::BusLayout> layout;
  const drivers::BusConfig* on = nullptr;
  if (!vehicle_file.empty()) {
    const vehicle::VehicleConfig v = vehicle::load_vehicle(vehicle_file);
    layout = vehicle::load_vehicle_can(v);
    for (const drivers::BusConfig& b : layout->buses) {
      if (b.interface == "sim:" + bus_name || b.name == bus_name) on = &b;
    }
    if (on == nullptr) {
      std::fprintf(stderr, "tandem-canbus dump: %s has no bus on sim:%s (its buses: ", vehicle_file.c_str(),
                   bus_name.c_str());
      for (const drivers::BusConfig& b : layout->buses)
        std::fprintf(stderr, "%s=%s ", b.name.c_str(), b.interface.c_str());
      std::fprintf(stderr, ")\n");
      return 2;
    }
  }
  install_signals();
  auto bus = drivers::SimBus::open(bus_name);
  const std::string me = "dump-" + std::to_string(getpid());
  auto port = bus->attach(me, {}, true);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const std::int64_t end_ns = seconds > 0 ? rt::monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9) : 0;
  std::int64_t printed = 0;
  drivers::CanFrame buf[64];
  char line[drivers::kCandumpLineMax];
  while (g_stop == 0 && (count <= 0 || printed < count) && (end_ns == 0 || rt::monotonic_ns() < end_ns)) {
    std::size_t n = 0;
    if (port->receive(buf, n) != drivers::CanStatus::kOk) return 1;
    for (std::size_t i = 0; i < n && (count <= 0 || printed < count); ++i) {
      (void)drivers::format_candump(buf[i], bus_name.c_str(), line);
      if (on != nullptr) {
        std::printf("%s  %s\n", line, drivers::describe_frame(*layout, *on, buf[i]).c_str());
      } else {
        std::puts(line);
      }
      ++printed;
    }
    if (n == 0) sleep_us(200);
  }
  return 0;
}

int cmd_stats(const std::string& bus_name, double interval_s) {
  auto bus = drivers::SimBus::open(bus_name);
  (void)bus->advance();
  drivers::SimBusStats a = bus->stats();
  drivers::SimBusStats b = a;
  if (interval_s > 0) {
    const std::int64_t end = rt::monotonic_ns() + static_cast<std::int64_t>(interval_s * 1e9);
    while (rt::monotonic_ns() < end) {
      (void)bus->advance();
      sleep_us(1000);
    }
    b = bus->stats();
  } else {
    a.busy_ns = 0;
    a.now_ns = a.since_ns;
  }
  const double span = static_cast<double>(b.now_ns - a.now_ns);
  const double load = span > 0 ? static_cast<double>(b.busy_ns - a.busy_ns) / span : 0.0;
  std::printf("bus %s: %u bit/s%s%s, clock %s\n", bus_name.c_str(), b.rates.nominal_bps,
              b.rates.data_bps ? ", FD data " : "",
              b.rates.data_bps ? (std::to_string(b.rates.data_bps) + " bit/s").c_str() : "",
              b.clock == drivers::BusClock::kWall ? "wall" : "lock-step");
  std::printf("load %.1f %% over %.3f s; frames %llu, error frames %llu, bits %llu (since start)\n",
              100.0 * load, span / 1e9, static_cast<unsigned long long>(b.frames),
              static_cast<unsigned long long>(b.error_frames), static_cast<unsigned long long>(b.bits));
  std::printf("  %-20s %-8s %-13s %5s %5s %10s %10s %8s %8s %8s %8s\n", "node", "attached", "state", "TEC",
              "REC", "tx", "rx", "dropped", "txfull", "rxover", "errors");
  for (const auto& n : b.nodes) {
    std::printf("  %-20s %-8s %-13s %5u %5u %10llu %10llu %8llu %8llu %8llu %8llu\n", n.name,
                n.attached ? "yes" : "no", drivers::to_string(n.state), n.tec, n.rec,
                static_cast<unsigned long long>(n.tx_frames), static_cast<unsigned long long>(n.rx_frames),
                static_cast<unsigned long long>(n.dropped), static_cast<unsigned long long>(n.tx_queue_full),
                static_cast<unsigned long long>(n.rx_overruns),
                static_cast<unsigned long long>(n.error_frames));
  }
  return 0;
}

int cmd_inject(const InjectArgs& a) {
  auto bus = drivers::SimBus::open(a.bus);
  int slot = drivers::kAnyNode;
  if (!a.node.empty()) {
    slot = bus->node_slot(a.node);
    if (slot < 0) throw std::runtime_error("--node: no node '" + a.node + "' attached to bus " + a.bus);
  }
  if (a.kind == "clear") {
    bus->clear_faults();
    std::printf("cleared all faults on %s\n", a.bus.c_str());
    return 0;
  }
  if (a.kind == "recover") {
    if (slot < 0) throw std::runtime_error("recover needs --node");
    bus->recover(slot);
    std::printf("%s on %s: error counters cleared\n", a.node.c_str(), a.bus.c_str());
    return 0;
  }
  drivers::FaultSpec f;
  f.node = slot;
  f.count = a.count;
  f.every = a.every;
  f.babble_len = static_cast<std::uint8_t>(a.len);
  if (!a.id.empty()) {
    f.id = parse_id(a.id, "--id");
    f.id_mask = a.mask.empty() ? 0x1FFFFFFFU : parse_id(a.mask, "--mask");
  }
  f.delay_ns = static_cast<std::int64_t>(a.delay_us * 1000.0);
  if (a.kind == "drop")
    f.kind = drivers::FaultKind::kDrop;
  else if (a.kind == "corrupt")
    f.kind = drivers::FaultKind::kCorrupt;
  else if (a.kind == "delay")
    f.kind = drivers::FaultKind::kDelay;
  else if (a.kind == "silence")
    f.kind = drivers::FaultKind::kSilence;
  else if (a.kind == "babble")
    f.kind = drivers::FaultKind::kBabble;
  else if (a.kind == "error-passive")
    f.kind = drivers::FaultKind::kErrorPassive;
  else if (a.kind == "bus-off")
    f.kind = drivers::FaultKind::kBusOff;
  else if (a.kind == "link-down")
    f.kind = drivers::FaultKind::kLinkDown;
  const bool needs_node = f.kind == drivers::FaultKind::kSilence || f.kind == drivers::FaultKind::kBabble ||
                          f.kind == drivers::FaultKind::kErrorPassive ||
                          f.kind == drivers::FaultKind::kBusOff || f.kind == drivers::FaultKind::kLinkDown;
  if (needs_node && slot < 0) throw std::runtime_error(a.kind + " needs --node");
  if (f.kind == drivers::FaultKind::kBabble && a.id.empty()) throw std::runtime_error("babble needs --id");
  if (f.kind == drivers::FaultKind::kDelay && f.delay_ns <= 0)
    throw std::runtime_error("delay needs --delay-us > 0");
  if (bus->inject(f) < 0)
    throw std::runtime_error("fault table of " + a.bus + " is full (inject clear first)");
  std::printf("injected %s on %s%s%s\n", drivers::to_string(f.kind), a.bus.c_str(),
              a.node.empty() ? "" : (", node " + a.node).c_str(),
              a.id.empty() ? "" : (", id " + a.id).c_str());
  return 0;
}

int cmd_create(const std::string& bus_name, std::int64_t bitrate, std::int64_t data_bitrate,
               const std::string& clock, double seconds) {
  install_signals();
  drivers::SimBusConfig c;
  c.rates = {static_cast<std::uint32_t>(bitrate), static_cast<std::uint32_t>(data_bitrate)};
  c.clock = clock == "lockstep" ? drivers::BusClock::kLockStep : drivers::BusClock::kWall;
  auto bus = drivers::SimBus::create(bus_name, c);
  std::printf("created simulated bus %s (%lld bit/s%s), holding it; Ctrl-C to remove\n", bus_name.c_str(),
              static_cast<long long>(bitrate), data_bitrate ? ", FD" : "");
  std::fflush(stdout);
  const std::int64_t end = seconds > 0 ? rt::monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9) : 0;
  while (g_stop == 0 && (end == 0 || rt::monotonic_ns() < end)) {
    (void)bus->advance();
    sleep_us(1000);
  }
  return 0;
}

}  // namespace tandem::apps::canbus
