# Third-party packages used outside the pure libraries (all Debian packages,
# installed by scripts/setup-deps). Each becomes an imported target.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})
endif()
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
# Debian's mujocoConfig.cmake names a non-existent /usr/include/libqhull_r/, so
# the imported target is built here from the header and the library.
if(NOT TARGET mujoco::mujoco)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
  find_library(MUJOCO_LIBRARY mujoco REQUIRED)
  add_library(mujoco::mujoco UNKNOWN IMPORTED)
  set_target_properties(mujoco::mujoco PROPERTIES IMPORTED_LOCATION ${MUJOCO_LIBRARY})
  target_include_directories(mujoco::mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
endif()
# Test and benchmark dependencies: not needed by a package build
# (scripts/package: TANDEM_BUILD_TESTS=OFF, TANDEM_BUILD_BENCH=OFF).
if(NOT TANDEM_BUILD_TESTS AND NOT TANDEM_BUILD_BENCH)
  return()
endif()
# Orocos KDL is a test/benchmark oracle only; the controller never links it.
find_package(orocos_kdl REQUIRED)
if(NOT TARGET tandem_ext::kdl)
  find_library(KDL_LIBRARY orocos-kdl REQUIRED)
  add_library(tandem_ext::kdl UNKNOWN IMPORTED)
  set_target_properties(tandem_ext::kdl PROPERTIES IMPORTED_LOCATION ${KDL_LIBRARY})
  target_include_directories(tandem_ext::kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
endif()
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
