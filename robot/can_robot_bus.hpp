#pragma once
// The vehicle on its CAN buses (docs/can.md): CiA 402 CST arm drives, the
// holonomic base drive and the wrist F/T sensor, on SocketCAN or on the
// simulated buses tandem-sim serves. Per cycle: read() drains every bus,
// decodes TPDOs, heartbeats and EMCY, checks the watchdogs and fills the
// joint state; write() sends each node's RPDO and then the SYNC that makes
// the drives apply it and answer with fresh feedback (CiA 402 CST).
//
// Joint order (THEORY 1.4): base x, y, θ from the base drive's odometry
// (rates rotated from the base frame to world), then q1..qn from the drives
// with `joint` 1..n (n = the layout's arm_joints). The base's wrench target is the commanded generalized
// force rotated into the base frame.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/can/bus_layout.hpp"
#include "drivers/can/bus_open.hpp"
#include "drivers/ft_sensor/ft_codec.hpp"
#include "drivers/motor/cst_drive.hpp"
#include "drivers/motor/qdd_drive.hpp"
#include "robot/robot_io.hpp"

namespace tandem::robot {

/// Counters of the CAN side since start (RT thread writes, read after join).
struct CanIoStats {
  std::uint64_t cycles = 0;
  std::uint64_t incomplete_cycles = 0;  ///< some node's feedback missing this cycle
  std::uint64_t frames_rx = 0;
  std::uint64_t frames_tx = 0;
  std::uint64_t tx_refused = 0;  ///< frames the bus did not accept (queue full, bus-off)
  std::uint64_t max_missed_cycles = 0;
  std::string silent_node;   ///< first node the watchdog fired on (set outside the RT path)
  std::string dropped_node;  ///< first drive that left operation-enabled without a fault
  /// Drives whose last answer did not say disabled (drives_disabled()), in
  /// bus order, e.g. "j2 (operation-enabled), j3 (no answer)"; "" = all did.
  std::string not_disabled;
};

class CanRobotBus final : public Bus {
 public:
  /// How a bus of the layout becomes a port: drivers::open_controller_bus
  /// (SocketCAN or the simulated bus) on the vehicle; a bench may wrap that
  /// port (bench-control replays a cycle's frames from memory to time the
  /// controller's own decode and encode without the transport).
  using PortOpener = std::function<drivers::OpenedBus(const drivers::BusLayout&, const drivers::BusConfig&)>;

  /// Opens every bus of `layout` and builds the nodes; `feedback_timeout_cycles`
  /// = consecutive cycles without a node's feedback that fire the watchdog.
  /// @throws std::runtime_error naming the bus or node that is missing or unusable.
  CanRobotBus(const drivers::BusLayout& layout, std::uint32_t feedback_timeout_cycles,
              const PortOpener& open = default_opener());
  [[nodiscard]] static PortOpener default_opener();
  /// The time-based feedback watchdog: a drive whose newest feedback frame
  /// is this old (by the frame's own stamp, so a controller held for longer
  /// sees the age of what queued meanwhile) is silent, however few cycles
  /// ran. Frame stamps are then also what the heartbeat consumer ages. 0
  /// (default) = off, the cycle count alone: on the plant clock a cycle is
  /// the time and the simulated wire's stamps are on another clock.
  void set_feedback_timeout_ns(std::int64_t ns) noexcept { feedback_timeout_ns_ = ns; }
  CanRobotBus(const CanRobotBus&) = delete;
  CanRobotBus& operator=(const CanRobotBus&) = delete;
  ~CanRobotBus() override;

  /// Before the RT thread: SDO start-up configuration of every drive (CST
  /// mode, heartbeat time, SYNC period `cycle_period_us` in 0x1006, the
  /// abort-connection option 0x6007 = 1), NMT start on every bus, arm the
  /// heartbeat consumers. @throws std::runtime_error naming a node that does not answer.
  void start(std::uint32_t cycle_period_us);

  [[nodiscard]] IoStatus read(RobotState& state) noexcept override;
  [[nodiscard]] IoStatus write(const Command& cmd) noexcept override;
  [[nodiscard]] FeedbackWait await_feedback(std::int64_t timeout_ns, std::int64_t grace_ns) noexcept override;
  [[nodiscard]] bool drives_disabled() const noexcept override { return disabled_; }
  void stop_nodes() noexcept override;

  /// Valid after the RT thread ended.
  [[nodiscard]] CanIoStats stats() const;

 private:
  struct Port;
  /// An arm joint's drive: CiA 402 CST (`cst`) or a QDD protocol (`qdd`), one of the two.
  struct ArmDrive {
    std::optional<drivers::CstDrive> cst;
    std::optional<drivers::QddDrive> qdd;
    std::size_t port = 0;
    std::size_t joint = 0;  ///< index in the joint vector (q)
    std::uint32_t missed = 0;
    std::string name;
    std::uint32_t heartbeat_ms = 100;
  };
  [[nodiscard]] bool dispatch(std::size_t port, const drivers::CanFrame& f, std::int64_t now_ns) noexcept;
  /// Starts a cycle's feedback: every node's "fresh" marks cleared (once per cycle).
  void begin_feedback() noexcept;
  /// Drains every bus into the nodes; the frames taken. Bus-off into `faults`.
  std::size_t drain(std::int64_t now_ns, std::uint32_t& faults) noexcept;
  /// Every drive's TPDOs (and the F/T sample) of this cycle have arrived.
  [[nodiscard]] bool feedback_complete() const noexcept;
  /// Some node's feedback of this cycle has arrived (a TPDO or an F/T sample; heartbeats do not count).
  [[nodiscard]] bool any_feedback() const noexcept;

  std::vector<std::unique_ptr<Port>> ports_;
  std::vector<ArmDrive> arms_;
  std::optional<drivers::BaseDrive> base_;
  std::size_t base_port_ = 0;
  std::uint32_t base_missed_ = 0;
  std::string base_name_;
  std::uint32_t base_heartbeat_ms_ = 100;
  std::optional<drivers::FtSensor> ft_;
  std::size_t ft_port_ = 0;
  std::uint32_t timeout_cycles_ = 20;
  std::int64_t feedback_timeout_ns_ = 0;
  std::int64_t prev_read_ns_ = 0;  ///< `now` of the last read(): the oldest a frame's stamp counts as
  double cos_theta_ = 1.0,
         sin_theta_ = 0.0;  ///< base heading from the last odometry (write() rotates with it)
  CanIoStats stats_;
  int silent_index_ = -2;   ///< -2 none, -1 base, >= 0 arm drive
  int dropped_index_ = -2;  ///< the same for the first drive that dropped out
  /// Each drive's answer when stop_nodes() was called (arms, then the base):
  /// what stats().not_disabled names, the nodes being silent after the stop.
  struct AtStop {
    bool answered = false;
    bool applies_torque = true;
    const char* state = "";  ///< the protocol's name of its state (static strings)
  };
  /// Drive i's last answer (arms, then the base at arms_.size()).
  [[nodiscard]] AtStop answer_of(std::size_t i) const noexcept;
  std::vector<AtStop> at_stop_;
  bool stopped_nodes_ = false;
  bool disabled_ = false;        ///< every drive's feedback of this cycle says disabled
  bool feedback_begun_ = false;  ///< await_feedback() began this cycle's feedback
};

}  // namespace tandem::robot
