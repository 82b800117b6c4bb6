# sim/vehicle/: the simulated vehicle behind its CAN buses: the drive ends of
# drivers/ (CiA 402 drives, base drive, F/T sensor, unit conversion, brake
# model) around the plant, set up from the vehicle file and the scene.
tandem_library(sim_vehicle
  SOURCES sim_vehicle.cpp vehicle_plant.cpp
  DEPS tandem::sim tandem::vehicle tandem::scene tandem::control tandem::rt)
