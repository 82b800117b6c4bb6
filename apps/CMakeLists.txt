# apps/: the executables: argument parsing and wiring; the product code is in
# the libraries they link (docs/ARCHITECTURE.md).
add_executable(tandem-version tandem-version/main.cpp)
# MuJoCo's version from its header only: tandem-version is in the runtime
# package, which a vehicle installs without MuJoCo (tandem-sim links it).
target_link_libraries(tandem-version PRIVATE tandem::vehicle tandem::dynamics tandem::msgs)
target_include_directories(tandem-version SYSTEM PRIVATE $<TARGET_PROPERTY:mujoco::mujoco,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(tandem-version PRIVATE
  TANDEM_VERSION="${TANDEM_PACKAGE_VERSION}" TANDEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  TANDEM_NATIVE_FLAG=$<BOOL:${TANDEM_NATIVE}>)

# Later apps (tandem-dyn, tandem-rt, tandem-canbus, ...) add their folders here.
file(GLOB _app_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/tandem-*)
foreach(dir ${_app_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
