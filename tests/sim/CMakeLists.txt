tandem_gtest(sim_test SOURCES mujoco_model_test.cpp plant_test.cpp tip_friction_test.cpp LIBS tandem::sim)
tandem_gtest(closed_loop_test SOURCES closed_loop_test.cpp wipe_test.cpp
  LIBS tandem::sim tandem::control tandem::dynamics_urdf tandem::scene tandem::sim_vehicle tandem::vehicle LABELS integration)
tandem_gtest(team_carry_test SOURCES team_carry_test.cpp
  LIBS tandem::sim tandem::control tandem::cooperation tandem::team tandem::dynamics_urdf LABELS integration)
tandem_gtest(team_world_test SOURCES team_world_test.cpp
  LIBS tandem::sim_team tandem::robot tandem::team tandem::vehicle LABELS integration)
