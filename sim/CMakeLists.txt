# sim/: the MuJoCo plant and simulated drives/sensors. Depends on drivers and
# MuJoCo (and dynamics for scene data only).
tandem_library(sim
  SOURCES mujoco_model.cpp scene.cpp plant.cpp
  DEPS tandem::error tandem::drivers Eigen3::Eigen mujoco::mujoco)
add_subdirectory(vehicle)
