#pragma once
// The team of issue 15 in tandem-sim: one MuJoCo world (sim::TeamPlant)
// holding every vehicle of a team file and the object, each vehicle behind
// its own simulated CAN buses exactly as its vehicle file lays them out
// (one sim::SimVehicle of drive ends per member), so one tandem-rt per
// vehicle drives it as it drives a vehicle alone.
//
// Start: the object level at yaw 0, every vehicle at its nominal posture
// turned and placed so that its tool is at its grasp (the team file's grasp
// frame must be reachable so: level with the tool, its tilt the tool's),
// then the welds close. Brakes hold every joint until the drives come up,
// so the object hangs still on the arms; the controllers take the object's
// start pose from their own grasp when their drives come up.
//
// Clock: lock-step for the whole world: it steps one control period when
// the SYNC of the next round has arrived on every bus of every vehicle, so
// the slowest controller paces the team and every vehicle's cycle c reads
// the state at plant time c·T. A member that stops sending SYNC for
// kGone_ns (1 s) of wall time (its tandem-rt ended, after a fault) while
// another waits no longer paces the world: its drives drop out and brake,
// as real drives do when their master goes quiet, and the others go on. The
// team clock of the controllers is that plant time (tandem-rt --clock
// plant); the ground truth uses it too.
//
// With the controllers on their real-time clocks (set_realtime_team_clock)
// the world steps on its own 1 kHz wall clock instead, as tandem-sim
// --clock realtime does for one vehicle, each member's drives answering
// every SYNC with the latest state: lock-step rounds would pair the k-th
// SYNC of every member, so one controller held by the host for n periods
// (it skips them) would leave every other n rounds behind for good. The
// team clock is then CLOCK_REALTIME, for the controllers and the ground
// truth.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/can/bus_layout.hpp"
#include "sim/team/team_truth.hpp"
#include "sim/team_plant.hpp"
#include "sim/vehicle/sim_vehicle.hpp"
#include "sim/vehicle/vehicle_plant.hpp"
#include "team/team_file.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::sim {

/// One member: its vehicle file and bus layout (instance name applied).
struct TeamVehicle {
  vehicle::VehicleConfig vehicle;
  drivers::BusLayout layout;
  SimOptions options;  ///< silence_node/silence_at_s of this member (clock: lock-step)
};

class TeamSim {
 public:
  /// Builds the world and every member's buses. `vehicles` in the team
  /// file's grasp order. @throws ConfigError naming the member and what does
  /// not fit (a grasp frame the vehicle cannot reach at its nominal
  /// posture, a URDF MuJoCo refuses, a bus that is not simulated).
  /// fast_wire: SimOptions::fast_wire for every member's buses.
  TeamSim(const team::TeamFile& team, std::vector<TeamVehicle> vehicles, bool fast_wire,
          double object_mass_scale = 1.0);
  ~TeamSim();
  TeamSim(const TeamSim&) = delete;
  TeamSim& operator=(const TeamSim&) = delete;

  /// One pass: every member's frames, then one world step per complete
  /// round (real-time: one step per period due). True if a SYNC was answered.
  bool serve(std::int64_t now_ns);
  /// Serves until `stop` or idle_timeout_s without a SYNC round (once one was seen).
  TeamReport run(const volatile bool& stop, double idle_timeout_s);
  [[nodiscard]] TeamReport report() const;
  /// The team task is sent over LCM (tandem-team), so this process does not
  /// know its common start: run() reads it from `path` once the file appears
  /// (one number, seconds on the team clock; scripts/run-team writes it
  /// from tandem-team's answer) and starts the ground truth's reference there.
  void watch_start_file(std::string path) { start_file_ = std::move(path); }
  /// The controllers run on their real-time clocks: the world steps on its
  /// own wall clock, and the ground truth's team clock is CLOCK_REALTIME at
  /// each step. Before run().
  void set_realtime_team_clock(bool on) noexcept { realtime_team_clock_ = on; }
  [[nodiscard]] TeamPlant& plant() noexcept { return *plant_; }
  [[nodiscard]] std::size_t members() const noexcept { return vehicles_.size(); }

 private:
  team::TeamFile team_;
  std::vector<TeamVehicle> vehicles_;
  std::unique_ptr<TeamPlant> plant_;
  std::vector<std::unique_ptr<TeamMemberPlant>> member_plants_;
  std::vector<std::unique_ptr<SimVehicle>> sims_;
  double period_s_ = 1e-3;
  std::optional<TeamTruth> truth_;
  std::string start_file_;
  bool realtime_team_clock_ = false;
  std::int64_t next_start_check_ns_ = 0;
  /// A member whose SYNC rounds stopped (its controller ended) for this long
  /// of wall time, while another member waits, no longer paces the world:
  /// its drives drop out (brakes) and the others go on. Longer than the
  /// plant clock's 0.5 s without feedback (robot::ControlLoop), so a member
  /// that is still running never sees a world without that member: it faults
  /// on the frozen world first (drive-silent), unless its tandem-side has
  /// stopped it already (team-stop). And a VM stall of a healthy member is
  /// not taken for its end.
  static constexpr std::int64_t kGone_ns = 1'000'000'000;
  std::vector<bool> gone_, seen_, ready_;  ///< ready_: this pass's SYNC rounds (kept, not reallocated)
  std::vector<std::int64_t> last_round_ns_;
  std::int64_t next_step_ns_ = 0;  ///< real-time world: the next step's wall time
  bool serve_realtime(std::int64_t now_ns);
  void measure();
  /// A member that stopped sending SYNC while another still does: its drives drop out.
  bool drop_quiet_members(std::int64_t now_ns, bool any_ready);
};

}  // namespace tandem::sim
