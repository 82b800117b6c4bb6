#pragma once
// The seams of the control cycle: a bus (CanRobotBus: CAN drives and F/T
// sensor; NullBus without hardware) and a controller (WbcController: the
// operational-space law; ZeroTorqueController for bring-up).
// Everything here is called from the RT thread: noexcept, no allocation.
#include <array>
#include <cstdint>

#include "gains/table.hpp"
#include "ipc/shm_layout.hpp"

namespace tandem::robot {

enum class IoStatus { kOk, kTimeout, kFault };

/// How a plant-clock wait for feedback ended (Bus::await_feedback).
enum class FeedbackWait : std::uint8_t {
  kComplete,  ///< every node's feedback arrived
  kPartial,   ///< some of it arrived, the rest did not within the grace time (or a bus fault)
  kNothing,   ///< nothing arrived within the timeout: the plant is not stepping
};

/// Measured state of one cycle (flat, STYLE.md 18): fixed capacity, the
/// first n_joints entries used (the vehicle's joint count, set once before
/// the first cycle; a bus fills those entries).
struct RobotState {
  std::uint32_t n_joints = 0;
  /// The loop's clock at this state, s: the plant's time with the plant
  /// clock (the same for every vehicle of a team), else the periods since the first cycle.
  double clock_s = 0.0;
  std::array<double, shm::kMaxJoints> q_rad{};
  std::array<double, shm::kMaxJoints> dq_rad_s{};
  std::array<double, shm::kMaxJoints> tau_meas_Nm{};
  std::array<double, 6> wrench_sensor_N_Nm{};
  bool wrench_valid = false;  ///< a fresh, unsaturated F/T sample
  bool ready = false;         ///< every drive operation-enabled: torque is applied
  std::uint32_t fault_bits = 0;
};

/// The cycle's command: tau_Nm's first n_joints entries (the state's count).
struct Command {
  std::array<double, shm::kMaxJoints> tau_Nm{};
  bool brakes = false;           ///< engage brakes (safe state)
  std::uint32_t fault_bits = 0;  ///< controller faults (shm::FaultBit): the loop goes to the safe state
};

class Bus {
 public:
  virtual ~Bus() = default;
  /// Drains received frames into `state`. RT-safe.
  [[nodiscard]] virtual IoStatus read(RobotState& state) noexcept = 0;
  /// Sends `cmd`. RT-safe.
  [[nodiscard]] virtual IoStatus write(const Command& cmd) noexcept = 0;
  /// The plant clock (tandem-rt --clock plant): waits until every node's
  /// feedback to the last SYNC has arrived, at most `timeout_ns`, and at most
  /// `grace_ns` after the first of it arrived (a silent node then counts as
  /// missed, as on the real-time clock). RT-safe.
  [[nodiscard]] virtual FeedbackWait await_feedback(std::int64_t /*timeout_ns*/,
                                                    std::int64_t /*grace_ns*/) noexcept {
    return FeedbackWait::kComplete;
  }
  /// The safe stop's confirmation, after read(): every drive answered this
  /// cycle with a statusword that says its power stage is off
  /// (drivers::applies_torque false). A silent drive does not confirm. A
  /// bus without drives has nothing to confirm. RT-safe.
  [[nodiscard]] virtual bool drives_disabled() const noexcept { return true; }
  /// The safe stop's last resort when drives_disabled() does not come: NMT
  /// stop to every node of every bus (CiA 301), which ends their PDOs; a
  /// drive answers with its abort-connection reaction (0x6007). RT-safe.
  virtual void stop_nodes() noexcept {}
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The cycle's dynamics at the measured state, called before update() on
  /// every cycle that is not in the safe state and timed as the "dynamics"
  /// phase. Returns fault bits (0: none). RT-safe.
  [[nodiscard]] virtual std::uint32_t prepare(const RobotState& /*state*/) noexcept { return 0; }
  /// The gains to run with: once before the first cycle and once each time
  /// the loop adopts a new mailbox version, never per cycle. RT-safe.
  virtual void set_gains(const gains::Gains& /*gains*/) noexcept {}
  /// One control step (after prepare() on the same state). RT-safe.
  [[nodiscard]] virtual Command update(const RobotState& state, double dt_s) noexcept = 0;
  /// The task's last phase ended (the loop may then stop in the same cycle). RT-safe.
  [[nodiscard]] virtual bool done() const noexcept { return false; }
  /// Adds the controller's part of the cycle's telemetry (poses, σ_w, the
  /// gains read back from its configuration). RT-safe.
  virtual void fill_telemetry(shm::TelemetrySample& /*sample*/) const noexcept {}
};

/// No hardware: the state stays at rest, commands go nowhere (counted).
class NullBus final : public Bus {
 public:
  [[nodiscard]] IoStatus read(RobotState& s) noexcept override {
    s.ready = true;
    return IoStatus::kOk;
  }
  [[nodiscard]] IoStatus write(const Command&) noexcept override {
    ++writes_;
    return IoStatus::kOk;
  }
  [[nodiscard]] std::uint64_t writes() const noexcept { return writes_; }

 private:
  std::uint64_t writes_ = 0;
};

class ZeroTorqueController final : public Controller {
 public:
  [[nodiscard]] Command update(const RobotState&, double) noexcept override { return {}; }
};

}  // namespace tandem::robot
