# control/: control laws. Depends on dynamics (and Eigen through it).
tandem_library(control
  SOURCES gain_design.cpp orientation_error.cpp rotation.cpp min_jerk.cpp trajectory.cpp op_space_law.cpp contact_compensation.cpp coordination.cpp joint_limits.cpp whole_body_controller.cpp task_plan.cpp task_error.cpp
  DEPS tandem::dynamics)
