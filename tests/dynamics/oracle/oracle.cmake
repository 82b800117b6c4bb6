# Oracle glue (KDL, MuJoCo) shared by tests/dynamics and bench/dynamics.
# Always compiled for baseline x86-64, even in the native preset: Debian's KDL
# and MuJoCo are, and Eigen objects must not cross that boundary.
if(NOT TARGET tandem_dyn_oracles)
  add_library(tandem_dyn_oracles STATIC
    ${CMAKE_CURRENT_LIST_DIR}/kdl_oracle.cpp ${CMAKE_CURRENT_LIST_DIR}/mujoco_oracle.cpp)
  target_link_libraries(tandem_dyn_oracles PUBLIC tandem::flags tandem_ext::kdl mujoco::mujoco PkgConfig::URDFDOM
    Eigen3::Eigen)
  if(TANDEM_NATIVE)
    target_compile_options(tandem_dyn_oracles PRIVATE -march=x86-64 -mtune=generic)
  endif()
endif()
