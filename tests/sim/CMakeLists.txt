tandem_gtest(sim_test SOURCES mujoco_model_test.cpp plant_test.cpp LIBS tandem::sim)
