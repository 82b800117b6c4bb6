tandem_gtest(control_test
  SOURCES gain_design_test.cpp orientation_error_test.cpp trajectory_test.cpp op_space_law_test.cpp coordination_test.cpp
  LIBS tandem::control)
