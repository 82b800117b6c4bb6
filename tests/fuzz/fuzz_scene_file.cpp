// A scene file (config/scenes/*.toml: the plant scene and the task) as
// tandem-rt takes it: scene::load_scene, then the task's plan from a start
// pose (robot/wbc_controller.cpp, which turns the plan's std::exception into
// a ConfigError), evaluated over its whole duration. A tandem::Error is the
// expected end for a bad file, as is a plan refused that way; any other
// exception escapes and is a finding. A plan that is built must command
// finite targets at every time (it runs on the RT thread).
// Input: the file's text (corpus: config/scenes/).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "control/task_plan.hpp"
#include "error/error.hpp"
#include "scene/scene_file.hpp"
#include "tests/fuzz/config_sandbox.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace tandem;

void check_target(const control::TaskTarget& t) {
  FUZZ_CHECK(t.R_world.allFinite() && t.p_world_m.allFinite() && t.xdot.allFinite() && t.xddot.allFinite());
}

void run_plan(const scene::SceneFile& s) {
  // About where a PUMA 560 on the XR4000 holds its tool at the nominal posture.
  control::Pose start;
  start.p_world = Eigen::Vector3d(0.6, 0.0, 1.0);
  std::optional<control::TaskPlan> plan;
  try {
    plan.emplace(s.task, start);
  } catch (const std::exception&) {
    return;  // tandem-rt refuses the scene with a ConfigError
  }
  const double end_s = plan->duration_s();
  for (const double t_s : {0.0, plan->press_start_s(), plan->wipe_start_s(), 0.5 * end_s, end_s, end_s + 1.0})
    check_target(plan->evaluate(t_s).target);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::string path = fuzz::sandbox().write("scenes/fuzz.toml", text);
  try {
    run_plan(scene::load_scene(path));
  } catch (const Error&) {
    // refused with a report: what a bad file must get
  }
  return 0;
}
