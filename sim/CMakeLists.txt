# sim/: the MuJoCo plant and simulated drives/sensors. Depends on drivers and
# MuJoCo (and dynamics for scene data only).
tandem_library(sim
  SOURCES mujoco_model.cpp scene.cpp plant.cpp
  DEPS tandem::drivers Eigen3::Eigen mujoco::mujoco)
# sim/vehicle/: the simulated vehicle behind its CAN buses: the drive ends of
# drivers/ (CiA 402 drives, base drive, F/T sensor, unit conversion, brake
# model) around the plant, set up from the vehicle file and the scene.
tandem_library(sim_vehicle
  SOURCES vehicle/sim_vehicle.cpp
  DEPS tandem::sim tandem::vehicle tandem::scene tandem::control tandem::rt)
