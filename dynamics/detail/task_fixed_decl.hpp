#pragma once
// The declarations of the fixed-size operational-space paths
// (detail/task_fixed.hpp) without their definitions: op_space.cpp calls
// them through these, and each joint count is instantiated in its own file
// (op_space_fixed_*.cpp), because one file holding every n up to kMaxDof
// was the slowest step of every build (20 min under ASan in one compiler
// process, 7.5 min in release) and could not use a second core.
#include "dynamics/op_space.hpp"

namespace tandem::dynamics::detail {

template <int N, int M>
[[nodiscard]] Status task_quantities_fixed(const MatX& A_in, const VecX& b_in, const VecX& g_in,
                                           double length_scale_m, double effective_mass_cap_kg,
                                           TaskSpace& out) noexcept;

template <int NA, int M>
[[nodiscard]] Status arm_inverse_inertia_fixed(const MatX& A, const MatTX& J_task, double length_scale_m,
                                               TaskSpace& out) noexcept;

}  // namespace tandem::dynamics::detail

/// The explicit instantiations of one joint count n (both task sizes for
/// n ≥ 6, the 3-row task below), for the op_space_fixed_*.cpp files.
#define TANDEM_TASK_FIXED_INSTANCE(N, M)                                                                 \
  template ::tandem::dynamics::Status tandem::dynamics::detail::task_quantities_fixed<N, M>(             \
      const ::tandem::dynamics::MatX&, const ::tandem::dynamics::VecX&, const ::tandem::dynamics::VecX&, \
      double, double, ::tandem::dynamics::TaskSpace&) noexcept
