// tandem-canbus: inspect a simulated CAN bus and check a vehicle's bus layout.
//   load VEHICLE_FILE   worst-case load table; exit 1 if a bus is above its limit
//   dump BUS            frames in candump log format
//   stats BUS           load, frame and error counters per node
//   inject BUS KIND     fault injection (drop, corrupt, delay, silence, babble, error-passive, bus-off,
//                       link-down, clear, recover)
//   create BUS          create a simulated bus and hold it (for trying the tools)
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "apps/tandem-canbus/commands.hpp"

int main(int argc, char** argv) {
  using namespace tandem::apps::canbus;
  CLI::App app{"tandem-canbus: inspect a simulated CAN bus, check a vehicle's bus layout"};
  app.require_subcommand(1);

  std::string file, bus, clock = "wall";
  std::int64_t count = 0, bitrate = 1'000'000, data_bitrate = 0;
  double seconds = 0.0, interval = 1.0;
  InjectArgs inj;

  CLI::App* load = app.add_subcommand("load", "print the worst-case bus-load table of a vehicle file");
  load->add_option("VEHICLE_FILE", file, "vehicle file (config/vehicles/<name>.toml)")->required();
  CLI::App* dump = app.add_subcommand("dump", "print frames of a simulated bus in candump log format");
  dump->add_option("BUS", bus, "simulated bus name")->required();
  dump->add_option("--count", count, "stop after N frames (0: never)");
  dump->add_option("--seconds", seconds, "stop after S seconds (0: never)");
  std::string dump_vehicle;
  dump->add_option(
      "--vehicle", dump_vehicle,
      "decode each frame by the vehicle file's node names and protocols (after the candump line; "
      "not for canplayer)");
  CLI::App* stats = app.add_subcommand("stats", "print load and error counters of a simulated bus");
  stats->add_option("BUS", bus, "simulated bus name")->required();
  stats->add_option("--interval", interval, "measure the load over S seconds (0: since the bus started)");
  CLI::App* inject = app.add_subcommand("inject", "inject a fault into a simulated bus");
  inject->add_option("BUS", inj.bus, "simulated bus name")->required();
  inject
      ->add_option("KIND", inj.kind,
                   "drop|corrupt|delay|silence|babble|error-passive|bus-off|link-down|clear|recover")
      ->required()
      ->check(CLI::IsMember({"drop", "corrupt", "delay", "silence", "babble", "error-passive", "bus-off",
                             "link-down", "clear", "recover"}));
  inject->add_option("--node", inj.node, "node name (default: any node)");
  inject->add_option("--id", inj.id, "frame id to match (babble: the id sent), e.g. 0x181");
  inject->add_option("--mask", inj.mask, "id mask (default: exact id)");
  inject->add_option("--delay-us", inj.delay_us, "delay for KIND=delay, microseconds");
  inject->add_option("--count", inj.count, "frames to hit (default: until cleared)");
  inject->add_option("--every", inj.every, "drop, corrupt: hit one matching frame in N (100: 1 %)")
      ->check(CLI::Range(1, 1'000'000));
  inject->add_option("--len", inj.len, "babble payload length")->check(CLI::Range(0, 8));
  CLI::App* create = app.add_subcommand("create", "create a simulated bus and hold it until killed");
  create->add_option("BUS", bus, "simulated bus name")->required();
  create->add_option("--bitrate", bitrate, "nominal bitrate, bit/s")->check(CLI::Range(10'000, 1'000'000));
  create->add_option("--data-bitrate", data_bitrate, "FD data bitrate, bit/s (0: classical)")
      ->check(CLI::Range(0, 8'000'000));
  create->add_option("--clock", clock, "bus clock")->check(CLI::IsMember({"wall", "lockstep"}));
  create->add_option("--seconds", seconds, "exit after S seconds (0: until killed)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*load) return cmd_load(file);
    if (*dump) return cmd_dump(bus, count, seconds, dump_vehicle);
    if (*stats) return cmd_stats(bus, interval);
    if (*inject) return cmd_inject(inj);
    if (*create) return cmd_create(bus, bitrate, data_bitrate, clock, seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tandem-canbus: %s\n", e.what());
    return 2;
  }
  return 2;
}
