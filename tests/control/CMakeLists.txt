tandem_gtest(control_test
  SOURCES gain_design_test.cpp orientation_error_test.cpp trajectory_test.cpp op_space_law_test.cpp contact_compensation_test.cpp coordination_test.cpp task_plan_test.cpp task_error_test.cpp
  LIBS tandem::control)
tandem_gtest(control_alloc_test SOURCES whole_body_alloc_test.cpp LIBS tandem::control tandem::dynamics_urdf)
