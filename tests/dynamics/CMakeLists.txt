include(${CMAKE_CURRENT_SOURCE_DIR}/oracle/oracle.cmake)

tandem_gtest(dynamics_test SOURCES skew_test.cpp spatial_test.cpp numerics_test.cpp LIBS tandem::dynamics)

tandem_gtest(dynamics_oracle_test SOURCES oracle_test.cpp
  LIBS tandem::dynamics_urdf tandem_dyn_oracles)
target_compile_definitions(dynamics_oracle_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

tandem_gtest(dynamics_properties_test SOURCES properties_test.cpp LIBS tandem::dynamics_urdf)
target_compile_definitions(dynamics_properties_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

tandem_gtest(dynamics_urdf_test SOURCES urdf_errors_test.cpp LIBS tandem::dynamics_urdf)
target_compile_definitions(dynamics_urdf_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Counts allocations with the project's guard (allocation interposition in this binary).
tandem_gtest(dynamics_alloc_test SOURCES alloc_test.cpp LIBS tandem::dynamics_urdf tandem::rt_guard)
target_compile_definitions(dynamics_alloc_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

tandem_gtest(dynamics_tandem_dyn_test SOURCES tandem_dyn_test.cpp LIBS tandem::dynamics_urdf nlohmann_json::nlohmann_json)
target_compile_definitions(dynamics_tandem_dyn_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TANDEM_DYN_BIN="$<TARGET_FILE:tandem-dyn>")
add_dependencies(dynamics_tandem_dyn_test tandem-dyn)
