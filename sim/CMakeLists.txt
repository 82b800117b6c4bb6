# sim/: the MuJoCo plant and simulated drives/sensors. Depends on drivers and
# MuJoCo (and dynamics for scene data only).
tandem_library(sim
  SOURCES mujoco_model.cpp
  DEPS tandem::drivers mujoco::mujoco)
