// Explicit instantiations of the fixed-size operational-space path for
// n = 3..8 (and the 6-joint arm of sigma_w) (detail/task_fixed_decl.hpp says why one joint count per file).
#include "dynamics/detail/task_fixed.hpp"

TANDEM_TASK_FIXED_INSTANCE(3, 3);
TANDEM_TASK_FIXED_INSTANCE(4, 3);
TANDEM_TASK_FIXED_INSTANCE(5, 3);
TANDEM_TASK_FIXED_INSTANCE(6, 3);
TANDEM_TASK_FIXED_INSTANCE(7, 3);
TANDEM_TASK_FIXED_INSTANCE(8, 3);
TANDEM_TASK_FIXED_INSTANCE(6, 6);
TANDEM_TASK_FIXED_INSTANCE(7, 6);
TANDEM_TASK_FIXED_INSTANCE(8, 6);
template ::tandem::dynamics::Status tandem::dynamics::detail::arm_inverse_inertia_fixed<6, 6>(
    const ::tandem::dynamics::MatX&, const ::tandem::dynamics::MatTX&, double,
    ::tandem::dynamics::TaskSpace&) noexcept;
template ::tandem::dynamics::Status tandem::dynamics::detail::arm_inverse_inertia_fixed<6, 3>(
    const ::tandem::dynamics::MatX&, const ::tandem::dynamics::MatTX&, double,
    ::tandem::dynamics::TaskSpace&) noexcept;
