add_executable(tandem-rt main.cpp control_loop.cpp summary.cpp can_robot_bus.cpp wbc_controller.cpp task_report.cpp)
target_link_libraries(tandem-rt PRIVATE tandem::apps_common tandem::apps_scene tandem::rt tandem::rt_guard
  tandem::control tandem::dynamics_urdf tandem::drivers CLI11::CLI11 nlohmann_json::nlohmann_json)
