#include "sim/vehicle/sim_vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include <mujoco/mujoco.h>
#include <Eigen/Geometry>

#include "control/orientation_error.hpp"
#include "drivers/motor/canopen.hpp"
#include "drivers/motor/cst_drive.hpp"
#include "drivers/motor/drive_scaling.hpp"
#include "drivers/motor/sim_qdd_drive.hpp"
#include "rt/periodic_clock.hpp"
#include "schema/config_error.hpp"

namespace tandem::sim {
namespace {

using drivers::CanFrame;
using drivers::PdoObject;

// Brake model of a drive that is not operation-enabled: a critically damped
// spring-damper at the joint's own inertia M_jj (ω_b = 40 rad/s), so it holds
// every joint alike and stays stable with the torque held over a 1 ms step
// (2 ω_b dt = 0.08; fixed gains of 400 N m s/rad went unstable on the wrist).
constexpr double kBrakeOmega_rad_s = 40.0;
constexpr std::int64_t kMaxTorquePermille = 1000;

std::int64_t clamp_i16(double v) noexcept {
  return static_cast<std::int64_t>(std::clamp(std::llround(v), -32768LL, 32767LL));
}

}  // namespace

struct SimVehicle::Bus {
  std::string name;
  std::unique_ptr<drivers::SimBus> bus;
  std::unique_ptr<drivers::SimBusPort> port;
  std::uint32_t sync_cob_id = drivers::kSyncCobId;
  bool sync_seen = false;  ///< a SYNC was consumed and not yet answered
  bool synced = false;     ///< real-time clock: a SYNC was consumed this pass
  std::uint64_t syncs_in = 0;
  std::uint64_t answers = 0;
  std::array<CanFrame, 256> rx{};
  std::vector<CanFrame> queue;  ///< received, in bus order
  std::size_t next = 0;         ///< first unconsumed frame of queue
  std::vector<CanFrame> out;
  std::int64_t cycle_first_ns = -1;  ///< stamp of the first frame since the last SYNC
  std::int64_t last_sync_ns = -1;
  rt::Histogram command_window;  ///< first frame of a cycle -> its SYNC (bus clock)
  rt::Histogram sync_interval;   ///< SYNC -> SYNC
};

struct SimVehicle::Drive {
  std::string name;
  bool base = false;
  std::optional<drivers::SimulatedCia402Node> node;  ///< a CiA 402 drive (arm or base), or
  std::optional<drivers::SimulatedQddDrive> qdd;     ///< a QDD arm drive
  std::size_t bus = 0;
  std::size_t joint = 0;  ///< arm: index in q; base: 0 (x, y, θ follow)
  drivers::DriveScaling scaling;
  std::int64_t heartbeat_period_ns = 0;
  std::int64_t next_heartbeat_ns = 0;
  bool enabled = false;
  std::array<double, 3> hold{};     ///< brake set point (base: x, y, θ)
  drivers::PdoValues targets_late;  ///< targets of the previous SYNC (drive_delay_cycles = 1)
  double qdd_tau_late_Nm = 0.0;     ///< the same for a QDD drive: its torque of the previous step
};

namespace {
std::int64_t plant_ns(double t_s) noexcept {
  return static_cast<std::int64_t>(std::llround(t_s * 1e9));
}
}  // namespace

SimVehicle::SimVehicle(const vehicle::VehicleConfig& vehicle, const drivers::BusLayout& layout,
                       const scene::SceneFile& scene, const SimOptions& options)
    : vehicle_(vehicle), options_(options) {
  period_s_ = static_cast<double>(vehicle.rt.period_ns) * 1e-9;
  delay_cycles_ = scene.drive_delay_cycles;
  sim::SceneSpec spec = scene.plant;
  spec.robot_urdf = vehicle.robot.urdf_path;
  spec.armature.assign(vehicle.robot.armature_kg_m2.begin(), vehicle.robot.armature_kg_m2.end());
  single_ = std::make_unique<SinglePlant>(spec);
  plant_ = single_.get();
  const std::size_t n_joints = vehicle.n_joints;
  if (plant_->dof() != static_cast<int>(n_joints)) {
    throw schema::ConfigError(vehicle.robot.urdf_path + ": MuJoCo sees " + std::to_string(plant_->dof()) +
                              " joints, " + vehicle.file + " describes " + std::to_string(n_joints) +
                              " (its per-joint arrays)");
  }
  if (scene.q_start && scene.q_start->size() != n_joints) {
    throw schema::ConfigError(scene.file + ": plant.q_start: has " + std::to_string(scene.q_start->size()) +
                              " values (allowed: one per joint of " + vehicle.file + ": " +
                              std::to_string(n_joints) + ")");
  }
  Eigen::VectorXd q0(static_cast<Eigen::Index>(n_joints));
  for (std::size_t i = 0; i < n_joints; ++i)
    q0(static_cast<Eigen::Index>(i)) = scene.q_start ? (*scene.q_start)[i] : vehicle.robot.q_nominal[i];
  single_->plant().set_state(q0, Eigen::VectorXd::Zero(q0.size()));
  const Eigen::Isometry3d T0 = plant_->T_world_tool();
  plan_.emplace(scene.task, control::Pose{T0.rotation(), T0.translation()});
  truth_.emplace(*plan_, period_s_);
  init_buses(layout, q0);
}

SimVehicle::SimVehicle(const vehicle::VehicleConfig& vehicle, const drivers::BusLayout& layout,
                       VehiclePlant& plant, const SimOptions& options)
    : vehicle_(vehicle), options_(options), plant_(&plant) {
  period_s_ = static_cast<double>(vehicle.rt.period_ns) * 1e-9;
  if (options.clock != SimClock::kLockStep)
    throw schema::ConfigError(vehicle.file + ": a team member is served on the lock-step clock only");
  if (plant.dof() != static_cast<int>(vehicle.n_joints)) {
    throw schema::ConfigError(vehicle.robot.urdf_path + ": MuJoCo sees " + std::to_string(plant.dof()) +
                              " joints, " + vehicle.file + " describes " + std::to_string(vehicle.n_joints) +
                              " (its per-joint arrays)");
  }
  init_buses(layout, plant.q());
}

void SimVehicle::init_buses(const drivers::BusLayout& layout, const Eigen::VectorXd& q0) {
  tau_ = Eigen::VectorXd::Zero(q0.size());
  for (const drivers::BusConfig& b : layout.buses) {
    if (b.interface.rfind("sim:", 0) != 0) {
      throw schema::ConfigError("bus " + b.name + ": interface \"" + b.interface +
                                "\" is not simulated; tandem-sim serves \"sim:<name>\" interfaces only");
    }
    auto bus = std::make_unique<Bus>();
    bus->name = b.name;
    bus->sync_cob_id = b.sync_cob_id;
    drivers::SimBusConfig c;
    c.rates = {b.bitrate_bps, b.fd ? b.data_bitrate_bps : 0};
    c.clock = options_.fast_wire ? drivers::BusClock::kLockStep : drivers::BusClock::kWall;
    bus->bus = drivers::SimBus::create(b.interface.substr(4), c);
    bus->port = bus->bus->attach("plant");
    const std::size_t bi = buses_.size();
    for (const std::string& nn : b.nodes) {
      const drivers::NodeConfig* n = layout.node(nn);
      if (n == nullptr) continue;  // validate_layout reported it already
      if (n->kind == drivers::NodeKind::kFtSensor) {
        ft_ = n->ft;
        ft_bus_ = bi;
        ft_name_ = nn;
        continue;
      }
      const bool qdd = n->kind == drivers::NodeKind::kQdd;
      auto d = std::unique_ptr<Drive>(
          new Drive{nn,
                    n->kind == drivers::NodeKind::kBaseDrive,
                    qdd ? std::nullopt : std::optional(drivers::SimulatedCia402Node(n->pdo)),
                    qdd ? std::optional(drivers::SimulatedQddDrive(n->qdd)) : std::nullopt,
                    bi,
                    0,
                    n->scaling,
                    static_cast<std::int64_t>(n->heartbeat_period_ms) * 1'000'000,
                    0,
                    false,
                    {},
                    {},
                    0.0});
      d->joint = d->base ? 0 : drivers::q_index_of_arm_joint(n->joint);
      drives_.push_back(std::move(d));
    }
    buses_.push_back(std::move(bus));
  }
  for (auto& d : drives_) {
    if (d->base) {
      d->hold = {q0(0), q0(1), q0(2)};
    } else {
      d->hold[0] = q0(static_cast<Eigen::Index>(d->joint));
    }
  }
  // Feedback for the first SYNC (prepared, not sent: no answer).
  answer_syncs();
  for (auto& b : buses_) {
    b->out.clear();
    b->answers = 0;
  }
}

SimVehicle::~SimVehicle() = default;

bool SimVehicle::silenced(const std::string& node) const noexcept {
  return options_.silence_at_s >= 0.0 && node == options_.silence_node &&
         report_.sim_time_s >= options_.silence_at_s;
}

void SimVehicle::receive_frames() {
  for (auto& b : buses_) {
    for (;;) {
      std::size_t n = 0;
      (void)b->port->receive(b->rx, n);
      for (std::size_t i = 0; i < n; ++i) {
        if (!b->rx[i].error) b->queue.push_back(b->rx[i]);
      }
      if (n < b->rx.size()) break;
    }
  }
}

bool SimVehicle::consume_to_sync(std::size_t bi) {
  // Frames are handled in bus order up to the next SYNC, so every step sees
  // exactly the targets that preceded its own SYNC, even when several cycles
  // queued up while this process was not scheduled.
  Bus& b = *buses_[bi];
  if (b.sync_seen) return true;
  while (b.next < b.queue.size()) {
    const CanFrame f = b.queue[b.next++];
    if (f.id == b.sync_cob_id && f.len == 0) {
      b.sync_seen = true;
      ++b.syncs_in;
      if (b.cycle_first_ns >= 0) b.command_window.record(f.stamp_ns - b.cycle_first_ns);
      if (b.last_sync_ns >= 0) b.sync_interval.record(f.stamp_ns - b.last_sync_ns);
      b.last_sync_ns = f.stamp_ns;
      b.cycle_first_ns = -1;
      break;
    }
    // The cycle's command frames (RPDOs, COB-IDs 0x200-0x57F) from the first
    // SYNC on: not start-up SDO/NMT, and not a babbling node's frames.
    if (b.cycle_first_ns < 0 && b.last_sync_ns >= 0 && f.id >= 0x200 && f.id < 0x580 && !f.extended)
      b.cycle_first_ns = f.stamp_ns;
    for (auto& d : drives_) {
      if (d->bus != bi) continue;
      if (d->qdd) {
        // Answered after the step; a QDD command opens the cycle's command window too.
        if (d->qdd->on_frame(f, plant_ns(report_.sim_time_s)) && b.cycle_first_ns < 0 && b.last_sync_ns >= 0)
          b.cycle_first_ns = f.stamp_ns;
        continue;
      }
      CanFrame reply[4];
      const std::size_t k = d->node->on_frame(f, reply);
      if (!silenced(d->name)) b.out.insert(b.out.end(), reply, reply + k);
    }
  }
  if (b.next == b.queue.size()) {
    b.queue.clear();
    b.next = 0;
  }
  return b.sync_seen;
}

void SimVehicle::send_heartbeats(std::int64_t now_ns) {
  for (auto& d : drives_) {
    if (!d->node || d->heartbeat_period_ns <= 0 || now_ns < d->next_heartbeat_ns) continue;
    d->next_heartbeat_ns = now_ns + d->heartbeat_period_ns;
    if (!silenced(d->name)) buses_[d->bus]->out.push_back(d->node->heartbeat());
  }
}

void SimVehicle::track_enable_state() {
  bool all = true;
  for (auto& d : drives_) {
    const bool en = !dropped_ && (d->qdd ? d->qdd->torque_enabled() : d->node->device().torque_enabled());
    if (d->enabled && !en) {
      // Dropped out: the brake holds where the joint is.
      const Eigen::VectorXd q = plant_->q();
      if (d->base) {
        d->hold = {q(0), q(1), q(2)};
      } else {
        d->hold[0] = q(static_cast<Eigen::Index>(d->joint));
      }
      if (all_enabled_ && report_.safe_stop_seen_s < 0.0) {
        report_.safe_stop_seen_s = report_.sim_time_s;
        q_at_stop_ = q;
      }
    }
    d->enabled = en;
    all = all && en;
  }
  bool none = true;
  for (const auto& d : drives_) none = none && !d->enabled;
  if (none && all_enabled_ && report_.all_disabled_s < 0.0) report_.all_disabled_s = report_.sim_time_s;
  if (all && !all_enabled_ && report_.first_enabled_s < 0.0) {
    report_.first_enabled_s = report_.sim_time_s;
    all_enabled_ = true;
    plant_->start_push_clock();  // the scene's push counts from the task's start
  }
}

double SimVehicle::brake(Eigen::Index joint, double dq, double dqd) {
  const double M_jj = plant_->joint_inertia(static_cast<int>(joint));  // at the last step
  return -M_jj * (kBrakeOmega_rad_s * kBrakeOmega_rad_s * dq + 2.0 * kBrakeOmega_rad_s * dqd);
}

void SimVehicle::apply_targets() {
  track_enable_state();
  const Eigen::VectorXd q = plant_->q();
  const Eigen::VectorXd qd = plant_->qd();
  q_before_ = q.head<2>();
  const bool late = delay_cycles_ > 0;
  for (auto& d : drives_) {
    if (d->qdd) {
      const auto j = static_cast<Eigen::Index>(d->joint);
      d->qdd->set_state(q(j), qd(j));
      const double now_Nm = d->qdd->torque_joint_Nm();  // within the drive's own limit
      // Torque off: the brake holds a joint that has one; any other is free.
      const double off_Nm = d->qdd->config().brake ? brake(j, q(j) - d->hold[0], qd(j)) : 0.0;
      tau_(j) = d->enabled ? (late ? d->qdd_tau_late_Nm : now_Nm) : off_Nm;
      d->qdd_tau_late_Nm = now_Nm;
      continue;
    }
    const drivers::PdoValues& t = late ? d->targets_late : d->node->targets();
    if (d->base) {
      const double th = q(2), c = std::cos(th), s = std::sin(th);
      if (d->enabled) {
        const double fx =
            static_cast<double>(t[PdoObject::kBaseForceX]) * drivers::base_units::kForcePerCount_N;
        const double fy =
            static_cast<double>(t[PdoObject::kBaseForceY]) * drivers::base_units::kForcePerCount_N;
        tau_(0) = c * fx - s * fy;
        tau_(1) = s * fx + c * fy;
        tau_(2) = static_cast<double>(t[PdoObject::kBaseMomentZ]) * drivers::base_units::kMomentPerCount_Nm;
      } else {
        for (int k = 0; k < 3; ++k) tau_(k) = brake(k, q(k) - d->hold[static_cast<std::size_t>(k)], qd(k));
      }
    } else {
      const auto j = static_cast<Eigen::Index>(d->joint);
      // The drive limits its torque to 0x6072 (max torque, default 1000 ‰ =
      // the rated torque; the vehicle file sets rated = tau_max / gear).
      const std::int64_t permille =
          std::clamp<std::int64_t>(t[PdoObject::kTargetTorque], -kMaxTorquePermille, kMaxTorquePermille);
      tau_(j) =
          d->enabled ? drivers::joint_torque_Nm(d->scaling, permille) : brake(j, q(j) - d->hold[0], qd(j));
    }
    d->targets_late = d->node->targets();
  }
  plant_->set_torque(tau_);
}

void SimVehicle::drive_watchdogs() {
  const std::int64_t now_ns = plant_ns(report_.sim_time_s);
  for (auto& d : drives_) {
    if (d->qdd) {
      if (!d->qdd->watchdog(now_ns)) continue;
      if (report_.sync_watchdog_s < 0.0) {
        report_.sync_watchdog_s = report_.sim_time_s;
        report_.sync_watchdog_node = d->name;
        std::fprintf(stderr,
                     "tandem-sim %s: drive %s (%s): no command for %.0f ms while enabled: its own watchdog: "
                     "torque off\n",
                     vehicle_.name.c_str(), d->name.c_str(), drivers::to_string(d->qdd->config().protocol),
                     (report_.sim_time_s - report_.last_sync_s) * 1e3);
      }
      continue;
    }
    CanFrame emcy;
    if (!d->node->sync_watchdog(now_ns, emcy)) continue;
    if (!silenced(d->name)) buses_[d->bus]->out.push_back(emcy);
    if (report_.sync_watchdog_s < 0.0) {
      report_.sync_watchdog_s = report_.sim_time_s;
      report_.sync_watchdog_node = d->name;
      std::fprintf(
          stderr,
          "tandem-sim %s: drive %s: no SYNC for %.0f ms while enabled: its abort-connection reaction "
          "(0x6007 = fault): torque off, brakes\n",
          vehicle_.name.c_str(), d->name.c_str(), (report_.sim_time_s - report_.last_sync_s) * 1e3);
    }
  }
}

bool parse_drive_event(const std::string& text, DriveEvent& out) noexcept {
  if (text == "quick-stop") {
    out = DriveEvent::kQuickStop;
  } else if (text == "sto") {
    out = DriveEvent::kSafeTorqueOff;
  } else if (text == "ignore-disable") {
    out = DriveEvent::kIgnoreDisable;
  } else {
    return false;
  }
  return true;
}

void SimVehicle::drive_event() {
  if (options_.event == DriveEvent::kNone || report_.drive_event_s >= 0.0 ||
      report_.sim_time_s < options_.event_at_s)
    return;
  for (auto& d : drives_) {
    if (d->name != options_.event_node) continue;
    if (d->qdd) {
      // The QDD protocols have no quick stop or STO of their own: the event is a drive fault.
      d->qdd->raise_fault(0);
      report_.drive_event_s = report_.sim_time_s;
      std::fprintf(stderr, "tandem-sim %s: drive %s at %.3f s: a drive fault (%s has no quick stop or STO)\n",
                   vehicle_.name.c_str(), d->name.c_str(), report_.sim_time_s,
                   drivers::to_string(d->qdd->config().protocol));
      continue;
    }
    const char* what = "";
    switch (options_.event) {
      case DriveEvent::kQuickStop:
        d->node->device().quick_stop();
        what = "its own quick stop";
        break;
      case DriveEvent::kSafeTorqueOff:
        d->node->device().safe_torque_off();
        what = "safe torque off (STO)";
        break;
      case DriveEvent::kIgnoreDisable:
        d->node->set_ignore_disable(true);
        what = "ignores disabling controlwords from now on";
        break;
      case DriveEvent::kNone:
        break;
    }
    report_.drive_event_s = report_.sim_time_s;
    std::fprintf(stderr, "tandem-sim %s: drive %s at %.3f s: %s\n", vehicle_.name.c_str(), d->name.c_str(),
                 report_.sim_time_s, what);
  }
}

void SimVehicle::stepped() {
  ++report_.steps;
  report_.sim_time_s += period_s_;
  // On the plant's time: on the lock-step clock the world does not step
  // without SYNCs, so these fire only on a world with its own clock.
  drive_watchdogs();
  drive_event();
  if (options_.silence_at_s >= 0.0 && report_.silenced_at_s < 0.0 &&
      report_.sim_time_s >= options_.silence_at_s)
    report_.silenced_at_s = report_.sim_time_s;

  const Eigen::VectorXd q1 = plant_->q();
  const Eigen::VectorXd qd1 = plant_->qd();
  report_.base_travel_m += std::hypot(q1(0) - q_before_(0), q1(1) - q_before_(1));
  report_.base_final = q1.head<3>();
  report_.push_applied_s = plant_->push_applied_s();
  if (report_.min_abs_q.size() != static_cast<std::size_t>(q1.size()))
    report_.min_abs_q.assign(static_cast<std::size_t>(q1.size()), 1e9);
  for (Eigen::Index i = 0; i < q1.size(); ++i)
    report_.min_abs_q[static_cast<std::size_t>(i)] =
        std::min(report_.min_abs_q[static_cast<std::size_t>(i)], std::abs(q1(i)));
  if (q_at_stop_.size() == q1.size()) {
    report_.max_joint_travel_after_stop =
        std::max(report_.max_joint_travel_after_stop, (q1 - q_at_stop_).cwiseAbs().maxCoeff());
    report_.joint_travel_after_stop.resize(static_cast<std::size_t>(q1.size()), 0.0);
    for (Eigen::Index i = 0; i < q1.size(); ++i) {
      double& m = report_.joint_travel_after_stop[static_cast<std::size_t>(i)];
      m = std::max(m, std::abs(q1(i) - q_at_stop_(i)));
    }
  }
  for (Eigen::Index i = 3; i < qd1.size(); ++i)
    report_.max_joint_speed = std::max(report_.max_joint_speed, std::abs(qd1(i)));
  const Eigen::Vector3d f_contact_world = plant_->contact_force_world();
  if (plan_) measure_truth(f_contact_world);
  const Eigen::Vector3d p_tool = plant_->T_world_tool().translation();
  double f_contact = f_contact_world.norm();
  if (plan_ && plan_->has_force()) {
    const Eigen::Vector3d n = plan_->spec().wipe.push_dir.normalized();
    f_contact = std::max(0.0, f_contact_world.dot(n));
    const Eigen::Vector3d f_t = f_contact_world - f_contact * n;
    const Eigen::Vector3d v = (p_tool - p_tool_before_) / period_s_;
    if (f_contact > 1.0 && (v - v.dot(n) * n).norm() > 0.05) {
      ++report_.sliding_samples;
      report_.sum_friction_N += f_t.norm();
      report_.sum_mu += f_t.norm() / f_contact;
    }
  }
  p_tool_before_ = p_tool;
  if (f_contact > 0.0) {
    ++report_.contact_samples;
    report_.sum_contact_N += f_contact;
    report_.max_contact_N = std::max(report_.max_contact_N, f_contact);
  }
}

void SimVehicle::measure_truth(const Eigen::Vector3d& f_contact_world) {
  if (report_.first_enabled_s < 0.0) return;
  const double t = report_.sim_time_s - report_.first_enabled_s;
  if (t < 0.0 || (t >= plan_->duration_s() && !plan_->repeats())) return;
  const control::TaskStep step = plan_->evaluate(t);
  const Eigen::Isometry3d T = plant_->T_world_tool();
  const Eigen::Vector3d e = T.translation() - step.target.p_world_m;
  // The controller's own error measure (control::orientation_error), so the
  // ground truth and the task report's angles are the same quantity.
  const double e_ang = control::orientation_error(step.target.R_world, T.rotation()).norm();
  truth_->add(step, e, e_ang, f_contact_world);
}

void SimVehicle::answer_syncs(bool only_synced) {
  report_.last_sync_s = report_.sim_time_s;
  // Feedback of the current plant state, in drive units (quantized).
  const Eigen::VectorXd q = plant_->q();
  const Eigen::VectorXd qd = plant_->qd();
  for (auto& d : drives_) {
    if (d->qdd) {
      const auto j = static_cast<Eigen::Index>(d->joint);
      d->qdd->set_state(q(j), qd(j));
      continue;
    }
    drivers::PdoValues& fb = d->node->feedback();
    if (d->base) {
      using namespace drivers::base_units;
      const double th = q(2), c = std::cos(th), s = std::sin(th);
      fb[PdoObject::kBaseX] = std::llround(q(0) / kPositionPerCount_m);
      fb[PdoObject::kBaseY] = std::llround(q(1) / kPositionPerCount_m);
      fb[PdoObject::kBaseTheta] = std::llround(th / kAnglePerCount_rad);
      fb[PdoObject::kBaseVx] = clamp_i16((c * qd(0) + s * qd(1)) / kVelocityPerCount_m_s);
      fb[PdoObject::kBaseVy] = clamp_i16((-s * qd(0) + c * qd(1)) / kVelocityPerCount_m_s);
      fb[PdoObject::kBaseWz] = clamp_i16(qd(2) / kRatePerCount_rad_s);
    } else {
      const auto j = static_cast<Eigen::Index>(d->joint);
      fb[PdoObject::kPositionActual] = drivers::position_counts(d->scaling, q(j));
      fb[PdoObject::kVelocityActual] = drivers::velocity_counts_s(d->scaling, qd(j));
      fb[PdoObject::kTorqueActual] = drivers::target_torque_permille(d->scaling, tau_(j));
    }
  }
  for (std::size_t bi = 0; bi < buses_.size(); ++bi) {
    Bus& b = *buses_[bi];
    if (only_synced && !b.synced) continue;
    b.synced = false;
    ++b.answers;
    const CanFrame sync = drivers::encode_sync(b.sync_cob_id);
    for (auto& d : drives_) {
      if (d->bus != bi) continue;
      CanFrame reply[drivers::kMaxTpdos];
      const std::size_t k =
          d->qdd ? d->qdd->answer(plant_ns(report_.sim_time_s), reply) : d->node->on_frame(sync, reply);
      if (!silenced(d->name)) b.out.insert(b.out.end(), reply, reply + k);
    }
    if (ft_ && ft_bus_ == bi && !silenced(ft_name_)) {
      const sim::Vec6 w = plant_->sensor_wrench();
      std::array<std::int32_t, 6> raw{};
      std::uint8_t status = 0;
      const double limit = static_cast<double>(ft_->saturation_counts);
      for (int k = 0; k < 6; ++k) {
        // Channel order of the codec: forces in frame A, torques in frame B.
        const double v = k < 3 ? w(3 + k) * ft_->counts_per_N : w(k - 3) * ft_->counts_per_Nm;
        const double c = std::clamp(std::round(v), -limit, limit);
        if (std::abs(c) >= limit) status |= drivers::ft_status::kSaturated;
        raw[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(c);
      }
      CanFrame a, bb;
      drivers::encode_ft_sample(*ft_, raw, ft_seq_++, status, a, bb);
      b.out.push_back(a);
      b.out.push_back(bb);
    }
    b.sync_seen = false;
  }
}

namespace {
/// CPU time of the calling thread (a vDSO-less syscall, once per loop pass).
std::int64_t thread_cpu_ns() noexcept {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000LL + t.tv_nsec;
}
}  // namespace

void SimVehicle::advance_wire() {
  if (!options_.fast_wire) return;
  for (auto& b : buses_) b->bus->set_time_ns(b->bus->now_ns() + kFastWireStep_ns);
}

void SimVehicle::take_frames(std::int64_t now_ns) {
  advance_wire();
  receive_frames();
  send_heartbeats(now_ns);
}

bool SimVehicle::sync_ready() {
  bool all_sync = true;
  for (std::size_t bi = 0; bi < buses_.size(); ++bi) all_sync = consume_to_sync(bi) && all_sync;
  return all_sync;
}

std::size_t SimVehicle::drives_enabled() const noexcept {
  std::size_t n = 0;
  for (const auto& d : drives_) n += d->enabled ? 1U : 0U;
  return n;
}

void SimVehicle::flush() {
  for (auto& b : buses_) {
    std::size_t off = 0;
    while (off < b->out.size()) {
      std::size_t sent = 0;
      const std::span<const CanFrame> rest(b->out.data() + off, b->out.size() - off);
      (void)b->port->send(rest, sent);
      if (sent == 0) break;  // queue full: the rest goes next pass
      off += sent;
    }
    b->out.erase(b->out.begin(), b->out.begin() + static_cast<std::ptrdiff_t>(off));
    (void)b->bus->advance();
  }
  advance_wire();
}

void SimVehicle::step_alone() {
  apply_targets();
  single_->step(period_s_);
  stepped();
}

bool SimVehicle::serve(std::int64_t now_ns) {
  take_frames(now_ns);
  bool answered = false;
  if (options_.clock == SimClock::kLockStep) {
    // One plant step per SYNC round (the SYNC consumed on every bus).
    while (sync_ready()) {
      answered = true;
      ++report_.syncs;
      step_alone();
      answer_syncs();
    }
  } else {
    const std::int64_t period_ns = vehicle_.rt.period_ns;
    if (next_step_ns_ == 0) next_step_ns_ = now_ns + period_ns;
    const bool any_sync = take_syncs();
    if (now_ns >= next_step_ns_) {
      step_alone();
      next_step_ns_ += period_ns;
      if (next_step_ns_ < now_ns) next_step_ns_ = now_ns + period_ns;  // skip, never burst
    }
    if (any_sync) {
      answered = true;
      ++report_.syncs;
      answer_syncs(true);
    }
  }
  flush();
  return answered;
}

bool SimVehicle::take_syncs() {
  bool any_sync = false;
  for (std::size_t bi = 0; bi < buses_.size(); ++bi) {
    while (consume_to_sync(bi)) {
      any_sync = true;
      buses_[bi]->sync_seen = false;
      buses_[bi]->synced = true;
    }
  }
  return any_sync;
}

void SimVehicle::answer() {
  ++report_.syncs;
  answer_syncs(true);  // the buses whose SYNC take_syncs() consumed, as serve() on this clock
}

void SimVehicle::stepped_and_answer() {
  ++report_.syncs;
  stepped();
  answer_syncs();
}

void serve_until(const volatile bool& stop, double idle_timeout_s, LoopGaps& gaps,
                 const std::function<bool(std::int64_t)>& serve, const std::function<double()>& sim_time_s) {
  std::int64_t last_sync_ns = 0;
  std::int64_t last_pass_ns = 0;
  std::int64_t last_cpu_ns = 0;
  while (!stop) {
    const std::int64_t now = rt::monotonic_ns();
    const std::int64_t cpu = thread_cpu_ns();
    if (last_sync_ns != 0 && last_pass_ns != 0) {
      const double gap_ms = static_cast<double>(now - last_pass_ns) * 1e-6;
      if (gap_ms > gaps.max_loop_gap_ms) {
        gaps.max_loop_gap_ms = gap_ms;
        gaps.max_loop_gap_cpu_ms = static_cast<double>(cpu - last_cpu_ns) * 1e-6;
        gaps.max_loop_gap_end_s = sim_time_s();
      }
      if (gap_ms > 10.0) ++gaps.loop_gaps_over_10ms;
    }
    last_pass_ns = now;
    last_cpu_ns = cpu;
    if (serve(now)) last_sync_ns = now;
    if (last_sync_ns != 0 && static_cast<double>(now - last_sync_ns) * 1e-9 > idle_timeout_s) break;
    const timespec nap{0, 20'000};  // 20 us: the frames of a cycle arrive within ~0.5 ms
    ::clock_nanosleep(CLOCK_MONOTONIC, 0, &nap, nullptr);
  }
}

SimReport SimVehicle::run(const volatile bool& stop, double idle_timeout_s) {
  serve_until(
      stop, idle_timeout_s, report_.gaps, [this](std::int64_t now) { return serve(now); },
      [this] { return report_.sim_time_s; });
  return report();
}

SimReport SimVehicle::report() const {
  SimReport r = report_;
  r.joints = plant_->dof();
  if (truth_) r.truth = truth_->stats();
  for (const auto& b : buses_) {
    if (b->sync_interval.count() == 0) continue;
    r.buses.push_back(BusTiming{b->name, rt::percentiles(b->command_window),
                                rt::percentiles(b->sync_interval), b->syncs_in, b->answers});
  }
  for (const auto& d : drives_) {
    ++r.drives;
    if (d->qdd) {
      // Armed: a watchdog in the drive (moteus: as the commands wrote it; MIT, ODrive: its flash setting).
      const drivers::QddConfig& c = d->qdd->config();
      if (c.protocol == drivers::QddProtocol::kMoteus ? d->qdd->moteus_watchdog_s() > 0.0
                                                      : c.watchdog_s > 0.0)
        ++r.drives_abort_armed;
      continue;
    }
    const drivers::SimulatedCia402Node::OdEntry* option = d->node->object(0x6007, 0);
    if (option != nullptr && option->value != 0) ++r.drives_abort_armed;
  }
  return r;
}

}  // namespace tandem::sim
