# dynamics/: spatial algebra, Model/Workspace, RNEA, CRBA, Jacobians,
# operational-space quantities. Depends on Eigen only.
tandem_library(dynamics
  SOURCES spatial/skew.cpp model.cpp workspace.cpp kinematics.cpp rnea.cpp crba.cpp jacobian.cpp
          op_space.cpp sigma.cpp lambda_inv_recursive.cpp
  DEPS Eigen3::Eigen)

# dynamics/urdf/: Model from a URDF (urdfdom). Configuration time only; not part
# of the pure build (urdfdom has no arm64 package here).
if(NOT TANDEM_PURE_ONLY)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
  tandem_library(dynamics_urdf
    SOURCES urdf/urdf_model.cpp
    DEPS tandem::dynamics PkgConfig::URDFDOM)
endif()
