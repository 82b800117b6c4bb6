// romeo's [buses]/[nodes] on simulated buses: every bus of the vehicle file
// becomes a lock-step SimBus, the controller side opens it as tandem-rt
// would (open_controller_bus: filters from the layout), simulated drives and
// the F/T sensor answer. Checks that the layout works with the real codecs
// within one 1 ms cycle, and that the wire time SimBus measures stays below
// the worst-case load the bus-load proof computed (and is of its order).
#include <gtest/gtest.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <vector>

#include "drivers/can/bus_open.hpp"
#include "drivers/motor/sim_drive.hpp"
#include "vehicle/vehicle_can.hpp"

namespace tandem {
namespace {

using namespace drivers;

struct SimNode {
  const NodeConfig* cfg = nullptr;
  std::unique_ptr<SimulatedCia402Node> drive;  // drives
  std::unique_ptr<CstDrive> arm;               // controller side, arm drives
  std::unique_ptr<BaseDrive> base;             // controller side, base drive
  std::unique_ptr<FtSensor> ft;                // controller side, F/T
};

struct SimBusRig {
  std::unique_ptr<SimBus> owner;
  OpenedBus ctl;
  std::unique_ptr<SimBusPort> plant;
  std::vector<SimNode> nodes;
  std::uint8_t ft_seq = 0;
};

Cia402Node& node_of(SimNode& n) {
  return n.arm ? n.arm->node() : n.base->node();
}

TEST(VehicleCanSim, RomeoLayoutRunsOnSimulatedBusesWithinTheProof) {
  const vehicle::VehicleConfig v = vehicle::load_vehicle("config/vehicles/romeo.toml");
  BusLayout layout = vehicle::load_vehicle_can(v);
  const std::vector<BusLoad> proof = compute_bus_load(layout);
  std::vector<SimBusRig> rigs(layout.buses.size());
  for (std::size_t b = 0; b < layout.buses.size(); ++b) {
    BusConfig& bus = layout.buses[b];
    std::string name = bus.name;  // a private bus per test run
    name += "-t";
    name += std::to_string(getpid());
    bus.interface = "sim:";
    bus.interface += name;
    SimBusConfig sc;
    sc.rates = {bus.bitrate_bps, bus.fd ? bus.data_bitrate_bps : 0};
    sc.clock = BusClock::kLockStep;
    SimBusRig& r = rigs[b];
    r.owner = SimBus::create(name, sc);
    r.ctl = open_controller_bus(layout, bus);
    r.plant = r.owner->attach("plant");
    for (const std::string& nn : bus.nodes) {
      SimNode s;
      s.cfg = layout.node(nn);
      ASSERT_NE(s.cfg, nullptr);
      if (s.cfg->kind == NodeKind::kFtSensor) {
        s.ft = std::make_unique<FtSensor>(s.cfg->ft);
      } else {
        s.drive = std::make_unique<SimulatedCia402Node>(s.cfg->pdo);
        if (s.cfg->kind == NodeKind::kCia402Cst) {
          s.arm = std::make_unique<CstDrive>(s.cfg->pdo, s.cfg->scaling);
        } else {
          s.base = std::make_unique<BaseDrive>(s.cfg->pdo);
        }
        node_of(s).master().set_enabled(true);
      }
      r.nodes.push_back(std::move(s));
    }
    const CanFrame start = encode_nmt(NmtCommand::kStart, 0);
    std::size_t sent = 0;
    ASSERT_EQ(r.ctl.port->send({&start, 1}, sent), CanStatus::kOk);
  }

  auto plant_step = [](SimBusRig& r) {
    CanFrame in[64];
    std::size_t n = 0;
    ASSERT_EQ(r.plant->receive(in, n), CanStatus::kOk);
    for (std::size_t i = 0; i < n; ++i) {
      CanFrame out[16];
      std::size_t k = 0;
      for (SimNode& s : r.nodes) {
        if (s.drive) k += s.drive->on_frame(in[i], {out + k, 16 - k});
        if (s.ft && !in[i].error && in[i].id == kSyncCobId) {
          encode_ft_sample(s.cfg->ft, {1000, -2000, 3000, 4, 5, 6}, r.ft_seq, 0, out[k], out[k + 1]);
          k += 2;
        }
      }
      if (!in[i].error && in[i].id == kSyncCobId) ++r.ft_seq;
      std::size_t sent = 0;
      ASSERT_EQ(r.plant->send({out, k}, sent), CanStatus::kOk);
    }
  };

  std::int64_t t = 0;
  auto set_time = [&](std::int64_t to) {
    t = to;
    for (SimBusRig& r : rigs) r.owner->set_time_ns(t);
  };
  constexpr int kCycles = 40;
  constexpr int kMeasured = 10;
  std::vector<std::int64_t> busy_before(rigs.size());
  int incomplete_late_cycles = 0;
  for (int c = 0; c < kCycles; ++c) {
    const std::int64_t t0 = static_cast<std::int64_t>(c) * 1'000'000;
    if (c == kCycles - kMeasured) {
      for (std::size_t b = 0; b < rigs.size(); ++b) busy_before[b] = rigs[b].owner->stats().busy_ns;
    }
    for (SimBusRig& r : rigs) {  // cycle start: SYNC on every bus
      for (SimNode& s : r.nodes) {
        if (!s.ft) node_of(s).begin_cycle();
      }
      const CanFrame sync = encode_sync();
      std::size_t sent = 0;
      ASSERT_EQ(r.ctl.port->send({&sync, 1}, sent), CanStatus::kOk);
    }
    set_time(t0 + 60'000);
    for (SimBusRig& r : rigs) plant_step(r);
    set_time(t0 + 700'000);  // the controller reads its feedback 700 us into the cycle
    for (SimBusRig& r : rigs) {
      CanFrame in[64];
      std::size_t n = 0;
      ASSERT_EQ(r.ctl.port->receive(in, n), CanStatus::kOk);
      for (std::size_t i = 0; i < n; ++i) {
        bool used = false;
        for (SimNode& s : r.nodes) {
          if (!used) used = s.ft ? s.ft->on_frame(in[i]) : node_of(s).on_frame(in[i], t);
        }
        EXPECT_TRUE(used || in[i].error)
            << "the filters let through an unconsumed frame 0x" << std::hex << in[i].id;
      }
      std::vector<CanFrame> cmds;
      for (SimNode& s : r.nodes) {
        if (s.ft) {
          s.ft->end_cycle();
          continue;
        }
        if (c >= 10 && !node_of(s).feedback_complete()) ++incomplete_late_cycles;
        cmds.push_back(s.arm ? s.arm->command(5.0) : s.base->command({10.0, -20.0, 3.0}));
      }
      std::size_t sent = 0;
      ASSERT_EQ(r.ctl.port->send(cmds, sent), CanStatus::kOk);
    }
    set_time(t0 + 1'000'000);
    for (SimBusRig& r : rigs) plant_step(r);
  }

  EXPECT_EQ(incomplete_late_cycles, 0) << "every TPDO arrives within 700 us of SYNC on every bus";
  for (std::size_t b = 0; b < rigs.size(); ++b) {
    SimBusRig& r = rigs[b];
    for (SimNode& s : r.nodes) {
      if (s.ft) {
        EXPECT_FALSE(s.ft->sample().stale);
        EXPECT_DOUBLE_EQ(s.ft->sample().force_sensor_N[1], -2000.0 / s.cfg->ft.counts_per_N);
        continue;
      }
      EXPECT_EQ(s.drive->device().state(), Cia402State::kOperationEnabled) << s.cfg->name;
      EXPECT_EQ(node_of(s).state(), Cia402State::kOperationEnabled) << s.cfg->name;
      if (s.arm) {
        EXPECT_EQ(s.drive->targets()[PdoObject::kTargetTorque], target_torque_permille(s.cfg->scaling, 5.0))
            << s.cfg->name;
      } else {
        EXPECT_EQ(s.drive->targets()[PdoObject::kBaseForceY], -200) << "-20 N in 0.1 N";
      }
    }
    // Measured wire time per cycle (last 10 cycles) vs the proof's worst case.
    const double measured =
        static_cast<double>(r.owner->stats().busy_ns - busy_before[b]) / kMeasured / 1e9 * layout.cycle_hz;
    const double worst = proof[b].load();
    EXPECT_LE(measured, worst) << layout.buses[b].name << ": exact frames longer than the worst case";
    // Heartbeats are not simulated here (< 0.1 % of the cycle) and these
    // payloads stuff less than the worst case; measured 91-92 % of it.
    EXPECT_GE(measured, 0.85 * worst) << layout.buses[b].name;
    std::printf("bus %-6s measured %.1f %% of the cycle, worst case %.1f %%\n", layout.buses[b].name.c_str(),
                100 * measured, 100 * worst);
  }
}

}  // namespace
}  // namespace tandem
