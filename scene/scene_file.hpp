#pragma once
// config/scenes/<name>.toml: what the simulated world contains (surfaces,
// contact, sensor noise, deliberate model mismatch: read by tandem-sim) and
// the task the vehicle performs in it (read by tandem-rt and the in-process
// closed-loop tests). Every field is declared once in scene_file.cpp with
// type, unit, default and range (docs/scenes.md is generated from it);
// every problem is reported as `file:line: field: reason (allowed: ...)`,
// unknown keys included.
#include <optional>
#include <string>
#include <vector>

#include "control/task_plan.hpp"
#include "sim/scene.hpp"

namespace tandem::scene {

struct SceneFile {
  std::string file;
  std::string name;
  std::string description;
  /// Plant side (robot_urdf and armature come from the vehicle file).
  sim::SceneSpec plant;
  std::optional<std::vector<double>> q_start;  ///< initial joint state; default: the vehicle's q_nominal
  int drive_delay_cycles = 0;                  ///< drives apply a target this many SYNCs late (0 or 1)
  /// Controller side. Reach waypoints are offsets from the hand pose at the
  /// task start (`dp_m` in world, `drot_deg` a world rotation vector).
  control::TaskSpec task;
};

/// Loads and checks a scene file. @throws ConfigError listing every problem.
[[nodiscard]] SceneFile load_scene(const std::string& path);

namespace scene_schema {
[[nodiscard]] std::string markdown();
}

}  // namespace tandem::scene
