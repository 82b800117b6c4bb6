add_executable(tandem-rt main.cpp control_loop.cpp summary.cpp)
target_link_libraries(tandem-rt PRIVATE tandem::apps_common tandem::rt tandem::rt_guard CLI11::CLI11
  nlohmann_json::nlohmann_json)
