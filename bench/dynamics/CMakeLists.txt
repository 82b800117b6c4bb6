# bench-dynamics: tandem vs Orocos KDL vs MuJoCo (issue 3). Not a ctest test;
# run it through `scripts/bench dynamics`.
include(${PROJECT_SOURCE_DIR}/tests/dynamics/oracle/oracle.cmake)
add_executable(bench-dynamics bench_dynamics.cpp)
target_link_libraries(bench-dynamics PRIVATE tandem::dynamics_urdf tandem_dyn_oracles benchmark::benchmark)
target_compile_definitions(bench-dynamics PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TANDEM_NATIVE_BUILD=$<BOOL:${TANDEM_NATIVE}>)
set_target_properties(bench-dynamics PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
