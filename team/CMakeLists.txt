# team/: team files (config/teams/*.toml), the task several vehicles carry one
# object by (issue 15): object model, grasp assignment and geometry, the
# object's motion as timed segments, internal forces, gains; and the team
# target each vehicle evaluates on its own clock. Configuration-time loader
# (schema/), RT-safe evaluation.
tandem_library(team
  SOURCES team_file.cpp team_trajectory.cpp
  DEPS tandem::schema tandem::cooperation tandem::control)
