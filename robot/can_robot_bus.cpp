#include "robot/can_robot_bus.hpp"

#include <algorithm>
#include <optional>
#include <span>

#include <cmath>
#include <ctime>
#include <stdexcept>

#include "drivers/motor/canopen.hpp"
#include "drivers/motor/sdo_client.hpp"
#include "error/error.hpp"
#include "rt/periodic_clock.hpp"
#include "schema/config_error.hpp"

namespace tandem::robot {
namespace {
constexpr std::uint32_t kModeCst = 10;  ///< 0x6060 value: cyclic synchronous torque (CiA 402)
/// Frames sent per bus and cycle: one RPDO per drive, then the SYNC (the
/// constructor refuses a bus with more drives).
constexpr std::size_t kTxFramesPerCycle = 16;
/// Frames one receive() call takes: a cycle's TPDOs from the most drives a
/// bus may carry fit in one batch, heartbeats and EMCY in the next.
constexpr std::size_t kRxBatchFrames = 64;
static_assert((kTxFramesPerCycle - 1) * drivers::kMaxTpdos <= kRxBatchFrames);
/// Batches drained per bus and cycle: bounded, so a babbling bus cannot hold the cycle.
constexpr int kRxBatchesPerCycle = 8;
/// A port's route of a received 11-bit COB-ID to the one node that consumes
/// it: none, the F/T sensor, the base drive, or arm drive (value - kRouteArm0).
constexpr std::size_t kStdIds = 0x800;
constexpr std::uint8_t kRouteNone = 0, kRouteFt = 1, kRouteBase = 2, kRouteMit = 3, kRouteArm0 = 4;
static_assert(kRouteArm0 + shm::kMaxJoints <= 0xFF);
static_assert(kTxFramesPerCycle >= drivers::kQddMaxFramesPerCycle + 1);
}  // namespace

struct CanRobotBus::Port {
  std::string name;
  drivers::OpenedBus bus;
  /// Filled once at construction: a frame goes to its node with one lookup
  /// instead of being offered to every node on the bus (COB-IDs are unique
  /// per bus: validate_layout).
  std::array<std::uint8_t, kStdIds> route{};
  std::uint32_t sync_cob_id = drivers::kSyncCobId;
  bool canopen = false;  ///< carries CiA 402 nodes: NMT goes here
  /// MIT replies all come on the host's id: byte 0 (the drive's id) picks the drive.
  std::array<std::uint8_t, 256> mit_route{};
  /// moteus replies with 29-bit ids: the servo id (bits 14..8) picks the drive.
  std::array<std::uint8_t, 128> moteus_route{};
  std::array<drivers::CanFrame, kRxBatchFrames> rx{};
  std::array<drivers::CanFrame, kTxFramesPerCycle> tx{};
  std::size_t tx_count = 0;
  bool send_failed = false;  ///< the last send found the bus off or its interface down
};

CanRobotBus::PortOpener CanRobotBus::default_opener() {
  return [](const drivers::BusLayout& layout, const drivers::BusConfig& b) {
    return drivers::open_controller_bus(layout, b);
  };
}

CanRobotBus::CanRobotBus(const drivers::BusLayout& layout, std::uint32_t feedback_timeout_cycles,
                         const PortOpener& open)
    : timeout_cycles_(feedback_timeout_cycles) {
  // The vehicle file's loader has reported every issue with its file:line;
  // a layout built otherwise (tests, tools) is checked the same way here.
  schema::ConfigIssues issues;
  for (const auto check : {drivers::validate_layout, drivers::validate_drive_set}) {
    for (const drivers::LayoutIssue& i : check(layout))
      issues.add("bus layout", 0, i.field, i.reason, i.allowed);
  }
  // The vehicle file bounds it; a layout built in code must fit the state too.
  if (layout.arm_joints < 0 ||
      static_cast<std::size_t>(drivers::kBaseCoordinates + layout.arm_joints) > shm::kMaxJoints) {
    issues.add("bus layout", 0, "arm_joints", "out of range: " + std::to_string(layout.arm_joints),
               "0.." + std::to_string(shm::kMaxJoints - drivers::kBaseCoordinates));
  }
  issues.throw_if_any();
  arms_.reserve(static_cast<std::size_t>(layout.arm_joints));
  for (const drivers::BusConfig& b : layout.buses) {
    auto port = std::make_unique<Port>();
    port->name = b.name;
    port->sync_cob_id = b.sync_cob_id;
    port->canopen = drivers::has_canopen_nodes(layout, b);
    try {
      port->bus = open(layout, b);
    } catch (const std::exception& e) {
      throw IoError("bus " + b.name + " (" + b.interface + "): " + e.what() +
                    (b.interface.rfind("sim:", 0) == 0 ? " (is tandem-sim running for this vehicle?)" : ""));
    }
    const std::size_t pi = ports_.size();
    std::size_t rpdos = 0;
    const auto route = [&](std::uint32_t id, std::uint8_t to) {
      if (id < kStdIds) port->route[id] = to;
    };
    const auto route_node = [&](const drivers::Cia402NodeConfig& c, std::uint8_t to) {
      for (std::uint8_t i = 0; i < c.tpdo_count; ++i) route(c.tpdo[i].cob_id, to);
      route(drivers::kHeartbeatBase + c.node_id, to);
      route(drivers::kEmcyBase + c.node_id, to);
    };
    for (const std::string& nn : b.nodes) {
      const drivers::NodeConfig* n = layout.node(nn);  // exists: validate_layout
      switch (n->kind) {
        case drivers::NodeKind::kCia402Cst:
          route_node(n->pdo, static_cast<std::uint8_t>(kRouteArm0 + arms_.size()));
          arms_.push_back(ArmDrive{drivers::CstDrive(n->pdo, n->scaling), std::nullopt, pi,
                                   drivers::q_index_of_arm_joint(n->joint), 0, nn, n->heartbeat_period_ms});
          ++rpdos;
          break;
        case drivers::NodeKind::kQdd: {
          const drivers::QddConfig& q = n->qdd;
          const auto to = static_cast<std::uint8_t>(kRouteArm0 + arms_.size());
          std::array<drivers::QddRxId, 4> ids{};
          const std::size_t k = drivers::qdd_rx_ids(q, ids);
          for (std::size_t i = 0; i < k; ++i) {
            if (q.protocol == drivers::QddProtocol::kMit) {
              route(ids[i].id, kRouteMit);  // then byte 0
              port->mit_route[q.id] = to;
            } else if (ids[i].extended) {
              port->moteus_route[(ids[i].id >> 8) & 0x7FU] = to;
            } else {
              route(ids[i].id, to);
            }
          }
          arms_.push_back(ArmDrive{std::nullopt, drivers::QddDrive(q), pi,
                                   drivers::q_index_of_arm_joint(n->joint), 0, nn, 0});
          rpdos += drivers::kQddMaxFramesPerCycle;
          break;
        }
        case drivers::NodeKind::kBaseDrive:
          route_node(n->pdo, kRouteBase);
          base_.emplace(n->pdo);
          base_port_ = pi;
          base_name_ = nn;
          base_heartbeat_ms_ = n->heartbeat_period_ms;
          ++rpdos;
          break;
        case drivers::NodeKind::kFtSensor:
          route(n->ft.cob_id_a, kRouteFt);
          route(n->ft.cob_id_b, kRouteFt);
          ft_.emplace(n->ft);
          ft_port_ = pi;
          break;
      }
    }
    if (rpdos + 1 > port->tx.size()) {
      throw schema::ConfigError("bus " + b.name + ": " + std::to_string(rpdos) +
                                " command frames per cycle from its drives (allowed: at most " +
                                std::to_string(kTxFramesPerCycle - 1) + " per bus: one per drive)");
    }
    ports_.push_back(std::move(port));
  }
  at_stop_.resize(arms_.size() + 1);
}

CanRobotBus::~CanRobotBus() = default;

void CanRobotBus::start(std::uint32_t cycle_period_us) {
  // Start-up configuration over SDO while the nodes are pre-operational
  // (CiA 301/402): cyclic synchronous torque mode, the heartbeat the
  // consumer here watches, the SYNC period, and the abort-connection option
  // 1 (fault): a drive that loses its controller (SYNC, NMT) takes its
  // fault reaction instead of keeping the last torque. A node that does not
  // answer stops the start.
  drivers::SdoTiming timing;
  timing.idle = [] {
    const timespec nap{0, 100'000};
    ::nanosleep(&nap, nullptr);
  };
  const auto configure = [&](drivers::Cia402Node& node, std::size_t port, std::uint32_t heartbeat_ms,
                             bool cst, const std::string& name) {
    drivers::CanBus& bus = *ports_[port]->bus.port;
    const std::uint8_t id = node.config().node_id;
    try {
      if (cst) drivers::sdo_write(bus, id, 0x6060, 0, kModeCst, 1, timing);  // modes of operation
      drivers::sdo_write(bus, id, 0x1017, 0, heartbeat_ms, 2, timing);       // producer heartbeat time
      drivers::sdo_write(bus, id, 0x1006, 0, cycle_period_us, 4, timing);    // communication cycle period
      drivers::sdo_write(bus, id, 0x6007, 0, 1, 2, timing);                  // abort connection: fault
    } catch (const std::exception& e) {
      const std::string what = e.what();
      // A node that aborted answered: its abort code is the reason.
      if (what.find("no response") == std::string::npos)
        throw IoError("node " + name + " on bus " + ports_[port]->name + ": start-up SDO failed: " + what);
      // Why a node does not answer, from its heartbeat (up to 2.5 periods).
      drivers::SdoTiming listen = timing;
      listen.timeout_ns = std::max<std::int64_t>(250'000'000, std::int64_t{heartbeat_ms} * 2'500'000);
      const std::optional<drivers::NmtState> st = drivers::heartbeat_state(bus, id, listen);
      std::string why;
      if (!st) {
        why = "; no heartbeat from it either within " + std::to_string(listen.timeout_ns / 1'000'000) +
              " ms: is it powered, on this bus, with node id " + std::to_string(id) + "?";
      } else if (*st == drivers::NmtState::kStopped) {
        why =
            "; its heartbeat says NMT stopped, and a stopped node answers no SDO. A safe stop that no "
            "statusword confirmed ends with NMT stop to every node (tandem-rt exit 7, docs/safety.md): "
            "find why, then reset the drives (NMT reset node, or power-cycle) before starting again";
      } else {
        why = "; its heartbeat says " + drivers::nmt_state_name(*st);
      }
      throw IoError("node " + name + " on bus " + ports_[port]->name + ": start-up SDO failed: " + what +
                    why);
    }
  };
  for (auto& a : arms_) {
    if (a.cst) configure(a.cst->node(), a.port, a.heartbeat_ms, true, a.name);
  }
  configure(base_->node(), base_port_, base_heartbeat_ms_, false, base_name_);
  // The QDD drives' own start-up (ODrive: torque control, passthrough
  // input); their watchdogs and ranges are the drives' flash settings
  // (docs/drives.md).
  for (auto& a : arms_) {
    if (!a.qdd) continue;
    std::array<drivers::CanFrame, 2> frames{};
    const std::size_t k = a.qdd->startup_frames(frames);
    std::size_t sent = 0;
    if (k > 0 &&
        (ports_[a.port]->bus.port->send({frames.data(), k}, sent) != drivers::CanStatus::kOk || sent != k))
      throw IoError("node " + a.name + " on bus " + ports_[a.port]->name + ": start-up frames not sent");
  }

  const std::int64_t now = rt::monotonic_ns();
  for (auto& p : ports_) {
    if (!p->canopen) continue;
    const drivers::CanFrame nmt = drivers::encode_nmt(drivers::NmtCommand::kStart, 0);
    std::size_t sent = 0;
    if (p->bus.port->send({&nmt, 1}, sent) != drivers::CanStatus::kOk || sent != 1)
      throw IoError("bus " + p->name + ": NMT start not sent");
  }
  for (auto& a : arms_) {
    if (a.cst) {
      a.cst->node().start_heartbeat_watch(now);
      a.cst->node().master().set_enabled(true);
    } else {
      a.qdd->start_watch(now);
      a.qdd->set_enabled(true);
    }
  }
  base_->node().start_heartbeat_watch(now);
  base_->node().master().set_enabled(true);
}

bool CanRobotBus::dispatch(std::size_t port, const drivers::CanFrame& f, std::int64_t now_ns) noexcept {
  Port& p = *ports_[port];
  std::uint8_t to = kRouteNone;
  if (f.extended || f.id >= kStdIds) {
    to = p.moteus_route[(f.id >> 8) & 0x7FU];  // the only 29-bit frames tandem takes
  } else {
    to = p.route[f.id];
    if (to == kRouteMit) to = f.len > 0 ? p.mit_route[f.data[0]] : kRouteNone;
  }
  if (to == kRouteNone || to == kRouteMit) return false;
  if (to == kRouteFt) return ft_->on_frame(f);
  // The frame's own stamp (bus delivery or kernel receive), so that after a
  // stall what queued is as old as it is, not as fresh as the drain; kept
  // within [the previous read, now]: a stamp on another clock (the fast
  // simulated wire of a team run), one taken before a step of the wall
  // clock, or a frame from before the first cycle can look at most one
  // cycle plus the stall old, never older.
  std::int64_t at = now_ns;
  if (feedback_timeout_ns_ > 0) {
    const std::int64_t floor = prev_read_ns_ > 0 ? prev_read_ns_ : now_ns;
    at = std::clamp(f.stamp_ns, floor, now_ns);
  }
  if (to == kRouteBase) return base_->node().on_frame(f, at);
  ArmDrive& a = arms_[to - kRouteArm0];
  return a.cst ? a.cst->node().on_frame(f, at) : a.qdd->on_frame(f, at);
}

void CanRobotBus::begin_feedback() noexcept {
  for (auto& a : arms_) {
    if (a.cst) a.cst->node().begin_cycle();
    if (a.qdd) a.qdd->begin_cycle();
  }
  base_->node().begin_cycle();
  if (ft_) ft_->begin_cycle();
  feedback_begun_ = true;
}

std::size_t CanRobotBus::drain(std::int64_t now, std::uint32_t& faults) noexcept {
  std::size_t total = 0;
  for (std::size_t pi = 0; pi < ports_.size(); ++pi) {
    Port& p = *ports_[pi];
    for (int batch = 0; batch < kRxBatchesPerCycle; ++batch) {
      std::size_t n = 0;
      (void)p.bus.port->receive(p.rx, n);
      for (std::size_t i = 0; i < n; ++i) {
        if (!p.rx[i].error) (void)dispatch(pi, p.rx[i], now);
      }
      stats_.frames_rx += n;
      total += n;
      if (n < p.rx.size()) break;
    }
    const drivers::BusHealth h = p.bus.port->health();
    if (h.state == drivers::BusState::kBusOff || h.link_down || p.send_failed) faults |= shm::kFaultBusOff;
  }
  return total;
}

bool CanRobotBus::feedback_complete() const noexcept {
  for (const auto& a : arms_)
    if (a.cst ? !a.cst->node().feedback_complete() : !a.qdd->feedback_complete()) return false;
  if (!base_->node().feedback_complete()) return false;
  return !ft_ || ft_->fresh();
}

bool CanRobotBus::any_feedback() const noexcept {
  for (const auto& a : arms_)
    if (a.cst ? a.cst->node().any_feedback() : a.qdd->any_feedback()) return true;
  return base_->node().any_feedback() || (ft_ && ft_->fresh());
}

FeedbackWait CanRobotBus::await_feedback(std::int64_t timeout_ns, std::int64_t grace_ns) noexcept {
  const std::int64_t t0 = rt::monotonic_ns();
  if (!feedback_begun_) begin_feedback();
  std::int64_t first_ns = 0;
  std::uint32_t faults = 0;
  for (;;) {
    const std::int64_t now = rt::monotonic_ns();
    (void)drain(now, faults);
    // Feedback, not any frame: the drives' heartbeats go on while the plant
    // does not step, and must not turn "nothing" into "partial".
    if (first_ns == 0 && any_feedback()) first_ns = now;
    if (feedback_complete()) return FeedbackWait::kComplete;
    if (faults != 0) return FeedbackWait::kPartial;  // read() reports it
    if (first_ns != 0 && now - first_ns >= grace_ns) return FeedbackWait::kPartial;
    if (now - t0 >= timeout_ns) return first_ns != 0 ? FeedbackWait::kPartial : FeedbackWait::kNothing;
    const timespec nap{0, 100'000};  // a plant step takes ~0.5 ms: a few polls, not dozens
    ::clock_nanosleep(CLOCK_MONOTONIC, 0, &nap, nullptr);
  }
}

IoStatus CanRobotBus::read(RobotState& s) noexcept {
  const std::int64_t now = rt::monotonic_ns();
  if (!feedback_begun_) begin_feedback();
  feedback_begun_ = false;
  std::uint32_t faults = 0;
  (void)drain(now, faults);
  prev_read_ns_ = now;
  if (ft_) ft_->end_cycle();

  bool ready = true;
  bool complete = true;
  bool disabled = true;
  // One drive's watch, whatever its protocol: what its frames of this cycle said.
  struct Seen {
    bool complete, heartbeat_expired, fault, dropped_out, applies_torque, enabled;
    std::int64_t last_feedback_ns;
  };
  const auto watch = [&](const Seen& d, std::uint32_t& missed, int index) {
    if (d.complete) {
      missed = 0;
    } else {
      ++missed;
      complete = false;
    }
    if (missed > stats_.max_missed_cycles) stats_.max_missed_cycles = missed;
    const bool stale = feedback_timeout_ns_ > 0 && d.last_feedback_ns > 0 &&
                       now - d.last_feedback_ns >= feedback_timeout_ns_;
    if (d.heartbeat_expired || missed >= timeout_cycles_ || stale) {
      faults |= shm::kFaultDriveSilent;
      if (silent_index_ == -2) silent_index_ = index;
    }
    if (d.fault) faults |= shm::kFaultDrive;
    if (d.dropped_out) {
      faults |= shm::kFaultDriveDropout;
      if (dropped_index_ == -2) dropped_index_ = index;
    }
    disabled = disabled && d.complete && !d.applies_torque;
    // Ready = the drive applies torque. A cycle whose feedback is late still
    // gets a command (from the last state, 1 ms older): the watchdog above
    // decides when late becomes a fault.
    ready = ready && d.enabled;
  };
  const auto seen_cia402 = [&](const drivers::Cia402Node& n) {
    const drivers::Cia402State st = n.state();
    return Seen{n.feedback_complete(),
                n.heartbeat_expired(now),
                st == drivers::Cia402State::kFault || st == drivers::Cia402State::kFaultReactionActive ||
                    n.emcy_error_seen(),
                n.dropped_out(),
                drivers::applies_torque(st),
                st == drivers::Cia402State::kOperationEnabled,
                n.last_feedback_ns()};
  };
  const auto seen_qdd = [&](const drivers::QddDrive& d) {
    return Seen{d.feedback_complete(), d.heartbeat_expired(now), d.fault_seen(),
                d.dropped_out(),       d.applies_torque(),       d.state() == drivers::QddState::kEnabled,
                d.last_feedback_ns()};
  };
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    ArmDrive& a = arms_[i];
    watch(a.cst ? seen_cia402(a.cst->node()) : seen_qdd(*a.qdd), a.missed, static_cast<int>(i));
    const drivers::JointFeedback fb = a.cst ? a.cst->feedback() : a.qdd->feedback();
    s.q_rad[a.joint] = fb.q_rad;
    s.dq_rad_s[a.joint] = fb.dq_rad_s;
    s.tau_meas_Nm[a.joint] = fb.tau_Nm;
  }
  watch(seen_cia402(base_->node()), base_missed_, -1);
  const drivers::PlanarOdometry o = base_->odometry();
  cos_theta_ = std::cos(o.theta_rad);
  sin_theta_ = std::sin(o.theta_rad);
  const double c = cos_theta_, sn = sin_theta_;
  s.q_rad[0] = o.x_m;
  s.q_rad[1] = o.y_m;
  s.q_rad[2] = o.theta_rad;
  s.dq_rad_s[0] = c * o.vx_m_s - sn * o.vy_m_s;
  s.dq_rad_s[1] = sn * o.vx_m_s + c * o.vy_m_s;
  s.dq_rad_s[2] = o.wz_rad_s;
  if (ft_) {
    const drivers::FtSample w = ft_->sample();
    for (std::size_t k = 0; k < 3; ++k) {
      s.wrench_sensor_N_Nm[k] = w.torque_sensor_Nm[k];
      s.wrench_sensor_N_Nm[3 + k] = w.force_sensor_N[k];
    }
    s.wrench_valid = !w.stale && !w.saturated && !w.fault;
    // A saturated or faulty sensor is wrong now; a stale one is only late
    // (the controller's watchdog decides when late is too late).
    if (w.saturated || w.fault) faults |= shm::kFaultFtSensor;
  } else {
    s.wrench_valid = false;
  }
  disabled_ = disabled;
  ++stats_.cycles;
  if (!complete) ++stats_.incomplete_cycles;
  s.ready = ready && faults == 0;
  s.fault_bits = faults;
  return faults != 0 ? IoStatus::kFault : IoStatus::kOk;
}

IoStatus CanRobotBus::write(const Command& cmd) noexcept {
  for (auto& p : ports_) p->tx_count = 0;
  // The loop never sends a non-finite torque (ControlLoop); this layer does
  // not trust that either: such a command disables the drives.
  bool enable = !cmd.brakes;
  for (std::size_t i = 0; i < cmd.tau_Nm.size(); ++i) enable = enable && std::isfinite(cmd.tau_Nm[i]);
  for (auto& a : arms_) {
    Port& p = *ports_[a.port];
    const double tau_Nm = enable ? cmd.tau_Nm[a.joint] : 0.0;
    if (a.cst) {
      a.cst->node().master().set_enabled(enable);
      p.tx[p.tx_count++] = a.cst->command(tau_Nm);
    } else {
      a.qdd->set_enabled(enable);
      p.tx_count +=
          a.qdd->command(tau_Nm, std::span(p.tx).subspan(p.tx_count, drivers::kQddMaxFramesPerCycle));
    }
  }
  base_->node().master().set_enabled(enable);
  drivers::PlanarWrench w;
  if (enable) {
    const double c = cos_theta_, sn = sin_theta_;
    w.force_x_N = c * cmd.tau_Nm[0] + sn * cmd.tau_Nm[1];
    w.force_y_N = -sn * cmd.tau_Nm[0] + c * cmd.tau_Nm[1];
    w.moment_z_Nm = cmd.tau_Nm[2];
  }
  {
    Port& p = *ports_[base_port_];
    p.tx[p.tx_count++] = base_->command(w);
  }
  IoStatus status = IoStatus::kOk;
  for (auto& p : ports_) {
    p->tx[p->tx_count++] =
        drivers::encode_sync(p->sync_cob_id);  // last: the drives apply what came before it
    std::size_t sent = 0;
    const drivers::CanStatus st = p->bus.port->send({p->tx.data(), p->tx_count}, sent);
    stats_.frames_tx += sent;
    stats_.tx_refused += p->tx_count - sent;
    // Bus-off or the interface down (ENETDOWN): the next read() reports it.
    p->send_failed = st == drivers::CanStatus::kBusOff;
    if (p->send_failed) status = IoStatus::kFault;
  }
  return status;
}

void CanRobotBus::stop_nodes() noexcept {
  for (std::size_t i = 0; i <= arms_.size() && i < at_stop_.size(); ++i) at_stop_[i] = answer_of(i);
  stopped_nodes_ = true;
  const auto send = [&](Port& p, const drivers::CanFrame& f) {
    std::size_t sent = 0;
    (void)p.bus.port->send({&f, 1}, sent);
    stats_.frames_tx += sent;
    stats_.tx_refused += 1 - sent;
  };
  const drivers::CanFrame stop = drivers::encode_nmt(drivers::NmtCommand::kStop, 0);  // 0: every node
  for (auto& p : ports_) {
    if (p->canopen) send(*p, stop);
  }
  // The QDD protocols have no NMT: each drive's own "torque off" frame.
  for (auto& a : arms_) {
    if (a.qdd) send(*ports_[a.port], a.qdd->stop_frame());
  }
}

CanRobotBus::AtStop CanRobotBus::answer_of(std::size_t i) const noexcept {
  if (i < arms_.size() && arms_[i].qdd) {
    const drivers::QddDrive& d = *arms_[i].qdd;
    return {d.feedback_complete(), d.applies_torque(), drivers::to_string(d.state())};
  }
  const drivers::Cia402Node& node = i < arms_.size() ? arms_[i].cst->node() : base_->node();
  return {node.feedback_complete(), drivers::applies_torque(node.state()), drivers::to_string(node.state())};
}

CanIoStats CanRobotBus::stats() const {
  CanIoStats s = stats_;
  const auto name_of = [&](int index) {
    return index == -1 ? base_name_ : arms_[static_cast<std::size_t>(index)].name;
  };
  if (silent_index_ != -2) s.silent_node = name_of(silent_index_);
  if (dropped_index_ != -2) s.dropped_node = name_of(dropped_index_);
  // As the drives answered when the stop was given up on (after the NMT
  // stop they send no PDOs), else as they answer now.
  const auto add = [&](std::size_t i, const std::string& name) {
    const AtStop now = answer_of(i);
    const AtStop& a = stopped_nodes_ ? at_stop_[i] : now;
    if (a.answered && !a.applies_torque) return;
    if (!s.not_disabled.empty()) s.not_disabled += ", ";
    s.not_disabled += name + " (" + (a.answered ? a.state : "no answer") + ")";
  };
  for (std::size_t i = 0; i < arms_.size(); ++i) add(i, arms_[i].name);
  add(arms_.size(), base_name_);
  return s;
}

}  // namespace tandem::robot
