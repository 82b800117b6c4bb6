# scene/: scene files (config/scenes/*.toml): plain data for tandem-sim
# (sim::SceneSpec) and the task for tandem-rt (control::TaskPlan), and the
# task-error report as JSON. MuJoCo is not linked here.
tandem_library(scene
  SOURCES scene_file.cpp task_error_json.cpp
  DEPS tandem::schema tandem::control nlohmann_json::nlohmann_json)
