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
// spring-damper to where the joint was when the drive dropped out).
#include <array>
#include <cstdint>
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
#include "scene/scene_file.hpp"
#include "sim/plant.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::sim {

enum class SimClock { kLockStep, kRealTime };

struct SimOptions {
  SimClock clock = SimClock::kLockStep;
  std::string silence_node;    ///< this node stops answering (TPDO, heartbeat) ...
  double silence_at_s = -1.0;  ///< ... from this simulated time on (< 0: never)
};

/// Ground truth of a run (the plant's own view).
struct SimReport {
  int joints = 0;  ///< MuJoCo's joint count of the vehicle
  std::uint64_t steps = 0;
  std::uint64_t syncs = 0;
  double sim_time_s = 0.0;
  double first_enabled_s = -1.0;   ///< every drive operation-enabled for the first time
  double silenced_at_s = -1.0;     ///< when silence_node went quiet
  double safe_stop_seen_s = -1.0;  ///< first drive leaving operation-enabled after first_enabled_s
  std::uint64_t contact_samples = 0;
  double sum_contact_N = 0.0;  ///< normal contact force (|force| on the surfaces)
  double max_contact_N = 0.0;
  double base_travel_m = 0.0;
  double max_joint_speed = 0.0;
  // The plant loop's own gaps (wall time between two passes once SYNCs
  // flow): a long one means this process did not run, e.g. the VM's vCPU
  // was held, which the controller sees as silent drives.
  double max_loop_gap_ms = 0.0;
  std::uint64_t loop_gaps_over_10ms = 0;
  /// CPU time this thread used during the longest gap: near 0 when the
  /// process was held (the host), near the gap when it was busy (its own work).
  double max_loop_gap_cpu_ms = 0.0;
  double max_loop_gap_end_s = -1.0;  ///< simulated time when the longest gap ended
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
  /// The MuJoCo plant, for a caller that sets its state between passes.
  [[nodiscard]] sim::Plant& plant() noexcept { return *plant_; }

 private:
  struct Bus;
  struct Drive;
  void receive_frames();
  [[nodiscard]] bool consume_to_sync(std::size_t bus);
  void step_plant();
  void answer_syncs();
  void send_heartbeats(std::int64_t now_ns);
  void track_enable_state();
  [[nodiscard]] bool silenced(const std::string& node) const noexcept;

  const vehicle::VehicleConfig& vehicle_;
  scene::SceneFile scene_;
  SimOptions options_;
  double period_s_ = 1e-3;
  std::unique_ptr<sim::Plant> plant_;
  std::vector<std::unique_ptr<Bus>> buses_;
  std::vector<std::unique_ptr<Drive>> drives_;
  std::optional<drivers::FtSensorConfig> ft_;
  std::size_t ft_bus_ = 0;
  std::string ft_name_;
  std::uint8_t ft_seq_ = 0;
  Eigen::VectorXd tau_;
  void measure_truth(const Eigen::Vector3d& f_contact_world);
  [[nodiscard]] double brake(Eigen::Index joint, double dq, double dqd);
  SimReport report_;
  std::int64_t next_step_ns_ = 0;  ///< real-time clock: the plant's next 1 ms step
  bool all_enabled_ = false;
  std::optional<control::TaskPlan> plan_;
  std::optional<control::TaskErrorAccumulator> truth_;
};

}  // namespace tandem::sim
