# sim/team/: a team of simulated vehicles in one MuJoCo world (issue 15):
# sim::TeamPlant with every vehicle's drive ends (sim/vehicle/) on its own
# simulated buses, placed from the team file, and the object's ground truth;
# and the same world in one process with the vehicles' own controllers
# (robot::WbcController), for the centralized baseline.
tandem_library(sim_team
  SOURCES team_world.cpp team_truth.cpp team_sim.cpp in_process.cpp
  DEPS tandem::sim_vehicle tandem::team tandem::cooperation tandem::robot)
