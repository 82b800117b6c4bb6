# Oracle glue (KDL, MuJoCo) shared by tests/dynamics and bench/dynamics.
# Always compiled for baseline x86-64, even in the native preset: Debian's KDL
# and MuJoCo are, and Eigen objects must not cross that boundary. In the
# native preset it therefore does not take tandem::flags (which carries
# -march=native, and a target's own options cannot come after it).
if(NOT TARGET tandem_dyn_oracles)
  add_library(tandem_dyn_oracles STATIC
    ${CMAKE_CURRENT_LIST_DIR}/kdl_oracle.cpp ${CMAKE_CURRENT_LIST_DIR}/mujoco_oracle.cpp)
  target_link_libraries(tandem_dyn_oracles PUBLIC tandem_ext::kdl mujoco::mujoco PkgConfig::URDFDOM Eigen3::Eigen)
  if(TANDEM_NATIVE)
    target_include_directories(tandem_dyn_oracles PUBLIC ${PROJECT_SOURCE_DIR})
    target_compile_options(tandem_dyn_oracles PRIVATE -Wall -Wextra -Werror)
  else()
    target_link_libraries(tandem_dyn_oracles PUBLIC tandem::flags)
  endif()
endif()
