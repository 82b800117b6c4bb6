# dynamics/: spatial algebra, Model/Workspace, RNEA, CRBA, Jacobians,
# operational-space quantities. Depends on Eigen only.
# One joint count per file (detail/task_fixed_decl.hpp), up to
# TANDEM_FIXED_DOF_MAX (top-level CMakeLists.txt).
set(_fixed op_space_fixed_3_8.cpp)
# (RANGE 9 8 would count down and name op_space_fixed_8.cpp, which is in 3_8.)
if(TANDEM_FIXED_DOF_MAX GREATER_EQUAL 9)
  foreach(n RANGE 9 ${TANDEM_FIXED_DOF_MAX})
    list(APPEND _fixed op_space_fixed_${n}.cpp)
  endforeach()
endif()
tandem_library(dynamics
  SOURCES spatial/skew.cpp model.cpp workspace.cpp kinematics.cpp rnea.cpp crba.cpp jacobian.cpp
          op_space.cpp sigma.cpp lambda_inv_recursive.cpp ${_fixed}
  DEPS tandem::error Eigen3::Eigen)
set_property(SOURCE op_space.cpp APPEND PROPERTY COMPILE_DEFINITIONS TANDEM_FIXED_DOF_MAX=${TANDEM_FIXED_DOF_MAX})

# dynamics/urdf/: Model from a URDF (urdfdom). Configuration time only; not part
# of the pure build (urdfdom has no arm64 package here).
if(NOT TANDEM_PURE_ONLY)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
  tandem_library(dynamics_urdf
    SOURCES urdf/urdf_model.cpp
    DEPS tandem::dynamics PkgConfig::URDFDOM)
endif()

if(TANDEM_NATIVE)
  # GCC 12 with -march=native (AVX-512) reports a false "may be used
  # uninitialized" inside avx512fintrin.h for Eigen's vectorized 6×6 code, in
  # every file that inlines it (so PUBLIC). Native is a benchmark-only preset.
  target_compile_options(tandem_dynamics PUBLIC -Wno-maybe-uninitialized)
endif()
