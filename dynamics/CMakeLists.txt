# dynamics/: spatial algebra, Model/Workspace, RNEA, CRBA, Jacobians,
# operational-space quantities. Depends on Eigen only.
tandem_library(dynamics
  SOURCES spatial/skew.cpp
  DEPS Eigen3::Eigen)
