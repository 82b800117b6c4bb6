#pragma once
// The simulated vehicle behind the CAN buses: the MuJoCo plant (sim::Plant,
// never our dynamics) wrapped in the drive ends a real vehicle has — CiA 402
// CST arm drives, the holonomic base drive, the wrist F/T sensor — each
// answering on the simulated bus the vehicle file puts it on.
//
// Clocks: lock-step (default) advances the plant one control period per
// SYNC, after the SYNC has arrived on every bus, applying the torque targets
// the RPDOs carried before it (optionally one SYNC late), then answers each
// SYNC with TPDOs of the new state: deterministic in the plant, and as fast
// as the controller cycles. Real time advances the plant on its own 1 ms
// wall clock and answers SYNC with the latest state.
//
// A drive that is not operation-enabled holds its joint (brake model: a stiff
// spring-damper to where the joint was when the drive dropped out). A QDD
// drive (MIT, moteus, ODrive) holds it so only if its node says `brake`;
// otherwise the joint is free once the drive's torque is off.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/task_error.hpp"
#include "control/task_plan.hpp"
#include "drivers/can/bus_layout.hpp"
#include "drivers/can/sim_bus.hpp"
#include "drivers/ft_sensor/ft_codec.hpp"
#include "drivers/motor/sim_drive.hpp"
#include "rt/histogram.hpp"
#include "scene/scene_file.hpp"
#include "sim/plant.hpp"
#include "sim/vehicle/vehicle_plant.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::sim {

enum class SimClock { kLockStep, kRealTime };

/// Something a drive does on its own, at a set time (tests of the fault paths).
enum class DriveEvent : std::uint8_t {
  kNone,
  kQuickStop,      ///< its own quick stop (operation-enabled -> quick-stop-active)
  kSafeTorqueOff,  ///< STO: switch-on-disabled, no fault
  kIgnoreDisable,  ///< its CiA 402 layer ignores every disabling controlword from then on
};
/// "quick-stop", "sto", "ignore-disable" -> the event; false for anything else.
[[nodiscard]] bool parse_drive_event(const std::string& text, DriveEvent& out) noexcept;

struct SimOptions {
  SimClock clock = SimClock::kLockStep;
  /// The simulated wire's clock. False: wall time, every frame takes its
  /// bit time (what the bus-load proof budgets). True (a team on the plant
  /// clock): the buses run on a clock this process moves on by kFastWireStep_ns
  /// before and after each pass, so a cycle's frames are on the other side
  /// at once and the run is paced by the plant and the controllers only
  /// (the buses' load statistics then mean nothing).
  bool fast_wire = false;
  std::string silence_node;              ///< this node stops answering (TPDO, heartbeat) ...
  double silence_at_s = -1.0;            ///< ... from this simulated time on (< 0: never)
  DriveEvent event = DriveEvent::kNone;  ///< what happens to event_node ...
  std::string event_node;
  double event_at_s = -1.0;  ///< ... at this simulated time
};

/// The plant loop's own gaps (wall time between two passes once SYNCs
/// flow): a long one means this process did not run, e.g. the VM's vCPU
/// was held, which the controller sees as silent drives.
struct LoopGaps {
  double max_loop_gap_ms = 0.0;
  std::uint64_t loop_gaps_over_10ms = 0;
  /// CPU time this thread used during the longest gap: near 0 when the
  /// process was held (the host), near the gap when it was busy (its own work).
  double max_loop_gap_cpu_ms = 0.0;
  double max_loop_gap_end_s = -1.0;  ///< simulated time when the longest gap ended
};

/// The plant loop of tandem-sim (one vehicle or a team): serve(now) every
/// ~20 µs until `stop`, or until no SYNC was answered for idle_timeout_s
/// once one was; the loop's gaps into `gaps`.
void serve_until(const volatile bool& stop, double idle_timeout_s, LoopGaps& gaps,
                 const std::function<bool(std::int64_t)>& serve, const std::function<double()>& sim_time_s);

/// One bus's cycle as the drives see it, on the bus clock (end-of-frame
/// stamps of the wall-clock wire): each cycle the controller sends its
/// torque frames and then the SYNC on which the drives apply them.
struct BusTiming {
  std::string bus;
  /// First command frame (RPDO) of a cycle to the end of its SYNC: how long
  /// the bus took to carry the cycle's commands (bit times, arbitration
  /// against other traffic, the controller's send phase). The torques must be on the wire before the SYNC;
  /// this is the part of the period the bus used for it.
  rt::Percentiles command_window;
  /// SYNC to SYNC: the drives' own period (the controller's jitter as the
  /// drives see it).
  rt::Percentiles sync_interval;
  std::uint64_t syncs = 0;    ///< SYNCs the plant received on this bus
  std::uint64_t answers = 0;  ///< times its drives answered one (never more than syncs)
};

/// Ground truth of a run (the plant's own view).
struct SimReport {
  int joints = 0;  ///< MuJoCo's joint count of the vehicle
  std::uint64_t steps = 0;
  std::uint64_t syncs = 0;
  double sim_time_s = 0.0;
  double first_enabled_s = -1.0;   ///< every drive operation-enabled for the first time
  double silenced_at_s = -1.0;     ///< when silence_node went quiet
  double drive_event_s = -1.0;     ///< when SimOptions::event happened
  double safe_stop_seen_s = -1.0;  ///< first drive leaving operation-enabled after first_enabled_s
  double all_disabled_s = -1.0;    ///< every drive disabled, after first_enabled_s
  double last_sync_s = -1.0;       ///< the last SYNC answered
  int drives = 0;                  ///< CiA 402 drives simulated (arm and base)
  int drives_abort_armed = 0;      ///< of those, with an abort-connection option (0x6007) != 0
  double sync_watchdog_s = -1.0;   ///< a drive's own SYNC-loss watchdog fired (first time)
  std::string sync_watchdog_node;  ///< which drive
  /// After safe_stop_seen_s: the largest move of any joint from where it was then.
  double max_joint_travel_after_stop = 0.0;
  std::vector<double> joint_travel_after_stop;  ///< the same per joint (a QDD joint without a brake is free)
  std::uint64_t contact_samples = 0;
  double sum_contact_N = 0.0;  ///< contact force on the surfaces: the normal part in a wipe, else |force|
  double max_contact_N = 0.0;
  // Ground truth of the tip's friction in a wipe, while it slides along the
  // surface (> 5 cm/s) in contact: the tangential force and its ratio to the
  // normal force (the scene's μ when the plant's friction works).
  std::uint64_t sliding_samples = 0;
  double sum_friction_N = 0.0, sum_mu = 0.0;
  double base_travel_m = 0.0;
  Eigen::Vector3d base_final = Eigen::Vector3d::Zero();  ///< x, y (m), yaw (rad) at the last step
  double push_applied_s = 0.0;                           ///< how long the scene's push acted
  std::vector<double>
      min_abs_q;  ///< per joint, the smallest |q_i| of the run (the wrist singularity: q5 = 0)
  double max_joint_speed = 0.0;
  LoopGaps gaps;
  std::vector<BusTiming> buses;  ///< per bus, once SYNCs flowed
  // Ground truth against the scene's task, replayed on the plant's clock
  // from when every drive came up (the controller's task clock starts there
  // too, within a cycle): MuJoCo's tool pose and contact force, not what the
  // controller measured.
  control::TaskErrorStats truth;  ///< wipe: strokes; reach: reference at rest >= 0.5 s
};

class SimVehicle {
 public:
  /// Creates the simulated buses of the vehicle file (interfaces "sim:<name>")
  /// and the plant. @throws ConfigError / std::runtime_error naming what is wrong.
  SimVehicle(const vehicle::VehicleConfig& vehicle, const drivers::BusLayout& layout,
             const scene::SceneFile& scene, const SimOptions& options);
  /// The drive ends of one member of a team's world (lock-step only): the
  /// plant is already in its start state; the team host steps the world
  /// between apply_targets() and stepped() of every member. No scene task:
  /// the team host keeps the ground truth of the object.
  SimVehicle(const vehicle::VehicleConfig& vehicle, const drivers::BusLayout& layout, VehiclePlant& plant,
             const SimOptions& options);
  ~SimVehicle();
  SimVehicle(const SimVehicle&) = delete;
  SimVehicle& operator=(const SimVehicle&) = delete;

  /// Serves the buses until `stop` is set or, once a controller has been
  /// seen, no SYNC arrived for `idle_timeout_s`. Returns the report.
  SimReport run(const volatile bool& stop, double idle_timeout_s);

  /// One pass of run(): takes the frames that arrived, sends heartbeats, and
  /// answers every complete SYNC round (lock-step: after a plant step), then
  /// hands the queued frames to the buses. For a caller that paces the
  /// plant itself (bench-control); true when a SYNC was answered.
  bool serve(std::int64_t now_ns);
  /// The report so far (run() returns it at the end).
  [[nodiscard]] SimReport report() const;
  /// The MuJoCo plant, for a caller that sets its state between passes
  /// (a vehicle alone in its scene only).
  [[nodiscard]] sim::Plant& plant() noexcept { return single_->plant(); }

  // serve() in parts, for a team host that steps one world for every
  // member: take_frames(); while every member is sync_ready(): each
  // apply_targets(), one world step, each stepped(); then each flush().
  /// Takes the frames that arrived and queues the heartbeats due.
  void take_frames(std::int64_t now_ns);
  /// The SYNC of the next round has arrived on every bus (the frames before it handled).
  [[nodiscard]] bool sync_ready();
  /// The drives' torques (or brakes) for the coming step, into the plant.
  void apply_targets();
  /// After the world stepped one period: the report, and the SYNC answers of the new state.
  void stepped_and_answer();
  // A world on its own real-time clock instead (the team's controllers on
  // theirs): each pass take_frames(); take_syncs(); when a period is due each
  // apply_targets(), one world step, each stepped_only(); each answer() that
  // took a SYNC; each flush().
  /// Handles every frame queued, SYNCs included; true if any SYNC was among them.
  [[nodiscard]] bool take_syncs();
  /// After a world step on the world's own clock: the report only.
  void stepped_only() { stepped(); }
  /// The SYNC answers of the current state on each bus whose SYNC
  /// take_syncs() consumed.
  void answer();
  /// Hands the queued frames to the buses (fast_wire: and delivers them).
  void flush();
  /// fast_wire: delivers what the controller sent since the last pass.
  void advance_wire();
  static constexpr std::int64_t kFastWireStep_ns = 10'000'000;
  /// Every drive of this vehicle drops out and brakes from now on, whatever
  /// its controller sends: what real drives do when their master goes quiet
  /// (the team host's verdict on a member whose SYNCs stopped).
  void drop_out() noexcept { dropped_ = true; }
  /// Drives operation-enabled at the last step, of drives().
  [[nodiscard]] std::size_t drives_enabled() const noexcept;
  [[nodiscard]] std::size_t drives() const noexcept { return drives_.size(); }
  /// Simulated time when every drive was first enabled (< 0: not yet).
  [[nodiscard]] double first_enabled_s() const noexcept { return report_.first_enabled_s; }

 private:
  struct Bus;
  struct Drive;
  void receive_frames();
  [[nodiscard]] bool consume_to_sync(std::size_t bus);
  /// Answers the SYNC of every bus, or (`only_synced`, the real-time
  /// clock) of the buses whose SYNC this pass consumed: a drive answers the
  /// SYNCs it received, not another bus's.
  void answer_syncs(bool only_synced = false);
  void stepped();
  void step_alone();
  void send_heartbeats(std::int64_t now_ns);
  void track_enable_state();
  [[nodiscard]] bool silenced(const std::string& node) const noexcept;

  const vehicle::VehicleConfig& vehicle_;
  SimOptions options_;
  double period_s_ = 1e-3;
  std::unique_ptr<SinglePlant> single_;  ///< a vehicle alone in its scene (else a team member)
  VehiclePlant* plant_ = nullptr;
  int delay_cycles_ = 0;                                     ///< drive_delay_cycles
  Eigen::Vector2d q_before_ = Eigen::Vector2d::Zero();       ///< base x, y before the step
  Eigen::Vector3d p_tool_before_ = Eigen::Vector3d::Zero();  ///< MuJoCo's tool point before the step
  std::vector<std::unique_ptr<Bus>> buses_;
  std::vector<std::unique_ptr<Drive>> drives_;
  std::optional<drivers::FtSensorConfig> ft_;
  std::size_t ft_bus_ = 0;
  std::string ft_name_;
  std::uint8_t ft_seq_ = 0;
  Eigen::VectorXd tau_;
  Eigen::VectorXd q_at_stop_;  ///< the joints when the first drive left operation-enabled
  void drive_watchdogs();
  /// SimOptions::event, once its time has come.
  void drive_event();
  void measure_truth(const Eigen::Vector3d& f_contact_world);
  [[nodiscard]] double brake(Eigen::Index joint, double dq, double dqd);
  SimReport report_;
  std::int64_t next_step_ns_ = 0;  ///< real-time clock: the plant's next 1 ms step
  bool all_enabled_ = false;
  bool dropped_ = false;
  std::optional<control::TaskPlan> plan_;  ///< the scene's task (none for a team member)
  std::optional<control::TaskErrorAccumulator> truth_;
  void init_buses(const drivers::BusLayout& layout, const Eigen::VectorXd& q0);
};

}  // namespace tandem::sim
