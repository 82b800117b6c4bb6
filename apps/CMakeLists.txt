# apps/: the executables; the only folder that composes the others.
tandem_library(apps_common
  SOURCES common/parse.cpp common/config_error.cpp
          common/schema.cpp common/vehicle_schema.cpp common/vehicle_config.cpp
          common/gains_table.cpp common/gains_request.cpp common/gains_auth.cpp common/gains_gate.cpp
          common/vehicle_can.cpp
  DEPS PkgConfig::SODIUM tomlplusplus::tomlplusplus tandem::drivers)
# Scene files (config/scenes/): plain data for tandem-sim (sim::SceneSpec) and
# the task for tandem-rt (control::TaskPlan); MuJoCo is not linked here.
tandem_library(apps_scene
  SOURCES common/scene_file.cpp common/task_error_json.cpp
  DEPS tandem::apps_common tandem::control nlohmann_json::nlohmann_json)
# LCM glue of tandem-side and tandem-gains (issue 6).
add_subdirectory(side_common)

add_executable(tandem-version tandem-version/main.cpp)
target_link_libraries(tandem-version PRIVATE tandem::apps_common tandem::dynamics tandem::sim tandem::msgs)
target_compile_definitions(tandem-version PRIVATE
  TANDEM_VERSION="${PROJECT_VERSION}" TANDEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  TANDEM_NATIVE_FLAG=$<BOOL:${TANDEM_NATIVE}>)

# Later apps (tandem-dyn, tandem-rt, tandem-canbus, ...) add their folders here.
file(GLOB _app_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/tandem-*)
foreach(dir ${_app_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
