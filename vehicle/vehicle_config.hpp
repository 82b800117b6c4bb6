#pragma once
// The vehicle file (config/vehicles/<name>.toml): the one place a vehicle is
// described, on top of the robot-type file it names (vehicle/robot_type.hpp).
// load_vehicle() checks every field of the merged document against the
// schema in vehicle_schema.cpp and reports all problems at once, each in the
// file that holds it; the `[buses]` and `[nodes]` sections are accepted here
// and parsed by their own loader (vehicle/vehicle_can.*) from
// `VehicleConfig::doc`, which keeps source files and positions for its messages.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gains/table.hpp"
#include "schema/schema.hpp"

namespace tandem::vehicle {

/// Generalized coordinates of a vehicle: x_b, y_b, theta_b, then the arm's
/// joints (THEORY 1.4). A vehicle file's per-joint arrays say how many it
/// has (the URDF must agree): from kMinJoints (one arm joint) to kMaxJoints
/// (dynamics::kMaxDof, the shared-memory and bus layouts' capacity).
inline constexpr std::size_t kBaseJoints = 3;
inline constexpr std::size_t kMinJoints = kBaseJoints + 1;
inline constexpr std::size_t kMaxJoints = 16;

enum class RightsPolicy { kEnforce, kBestEffort };
enum class SafeState { kZeroTorqueBrakes, kJointDamping };

struct RtSettings {
  int core = 1;
  int priority = 80;
  std::int64_t period_ns = 1'000'000;
  int overrun_limit = 5;         ///< consecutive overruns that raise the fault
  int feedback_timeout_ms = 20;  ///< drive feedback watchdog
  RightsPolicy rights = RightsPolicy::kEnforce;
  int cpu_dma_latency_us = 0;  ///< value held on /dev/cpu_dma_latency; -1 = do not hold

  /// The feedback watchdog's length in control cycles (at least 1).
  [[nodiscard]] std::uint32_t feedback_timeout_cycles() const noexcept {
    const std::int64_t c = static_cast<std::int64_t>(feedback_timeout_ms) * 1'000'000LL / period_ns;
    return static_cast<std::uint32_t>(c < 1 ? 1 : c);
  }
};

struct RobotSettings {
  std::string urdf_path;                      ///< resolved relative to the folder of the file that set it
  std::string operational_frame;              ///< URDF link of the operational point
  std::vector<double> armature_kg_m2;         ///< per joint
  double effective_mass_cap_kg = 0.0;         ///< 0 = 10 x total robot mass (THEORY 3.3)
  double char_length_m = 0.5;                 ///< unit scaling length of THEORY 3.3
  std::vector<double> q_nominal;              ///< per joint: posture q_0, rad (m for x_b, y_b: unused)
  std::string sensor_frame;                   ///< URDF link of the F/T sensor frame
  std::string wrist_frame;                    ///< URDF link at the wrist centre
  double tool_mass_kg = 0.0;                  ///< load beyond the F/T sensor
  std::array<double, 3> tool_com_sensor_m{};  ///< its centre of mass, sensor frame
};

struct Limits {
  std::vector<double> q_min;  ///< rad (m for x_b, y_b)
  std::vector<double> q_max;
  std::vector<double> dq_max;   ///< rad/s (m/s)
  std::vector<double> tau_max;  ///< N m (N for x_b, y_b)
  double fstar_linear_max_m_s2 = 10.0;
  double fstar_angular_max_rad_s2 = 20.0;
  SafeState safe_state = SafeState::kZeroTorqueBrakes;
  double safe_damping_Nms_rad = 0.0;
  double posture_band_rad = 1.0;  ///< posture warning threshold (THEORY.md 6.3)
};

struct LcmSettings {
  std::string url;
  int telemetry_decimation = 1;
};

struct VehicleConfig {
  std::string file;  ///< path as given
  std::string name;  ///< [a-z0-9_]+, used in shm names and LCM channels
  /// Joints (kMinJoints..kMaxJoints): the length of every per-joint array.
  std::size_t n_joints = 0;
  RtSettings rt;
  RobotSettings robot;
  Limits limits;
  gains::GainValues gains{};  ///< initial gains, indexed like gains::kGainFields
  LcmSettings lcm;
  /// The merged document (vehicle file on its robot type), each node with its
  /// source file and position, for the [buses]/[nodes] loader.
  std::shared_ptr<const toml::table> doc;
};

/// Top-level sections and keys of the vehicle file, with their field tables.
namespace vehicle_schema {
[[nodiscard]] std::span<const schema::FieldSpec> top();
[[nodiscard]] std::span<const schema::FieldSpec> rt();
[[nodiscard]] std::span<const schema::FieldSpec> robot();
[[nodiscard]] std::span<const schema::FieldSpec> limits();
/// Built from kGainFields (gains/table.hpp), the one gains table.
[[nodiscard]] std::span<const schema::FieldSpec> gains();
[[nodiscard]] std::span<const schema::FieldSpec> lcm();
/// Markdown of every table above (docs/vehicle-file.md is generated from it).
[[nodiscard]] std::string markdown();
}  // namespace vehicle_schema

/// Loads and checks a vehicle file, on its robot type if it names one.
/// @throws ConfigError listing every problem (syntax, missing, type, range,
/// unknown key, cross-field, robot type), one `file:line: field: reason
/// (allowed: ...)` per line, `file` being the vehicle or the robot-type file.
[[nodiscard]] VehicleConfig load_vehicle(const std::string& path);

/// A vehicle name: [a-z0-9_]+, not empty (it names shared memory and LCM channels).
[[nodiscard]] bool valid_vehicle_name(std::string_view name) noexcept;

/// Runs a vehicle file under another name (`--name` of tandem-rt, tandem-sim,
/// tandem-side), so that two instances of one file on one machine keep apart:
/// shared memory, LCM channels and the gains key follow the name.
/// @throws ConfigError for an invalid name.
void set_instance_name(VehicleConfig& vehicle, const std::string& name);

}  // namespace tandem::vehicle
