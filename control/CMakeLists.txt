# control/: control laws. Depends on dynamics (and Eigen through it).
tandem_library(control
  SOURCES gain_design.cpp
  DEPS tandem::dynamics)
