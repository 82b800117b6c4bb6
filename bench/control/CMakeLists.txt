# bench-control: CPU time of one whole control cycle against the dynamics
# bundle (issue 14); docs/performance.md "Cycle compute". It runs the loop's
# RT section, so it links the RT guard to count the cycles' allocations.
add_executable(bench-control control_cycle_bench.cpp)
target_link_libraries(bench-control PRIVATE tandem::flags tandem::robot_loop tandem::sim_vehicle CLI11::CLI11
  nlohmann_json::nlohmann_json)
target_compile_definitions(bench-control PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench-control PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
