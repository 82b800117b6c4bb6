// Explicit instantiations of the fixed-size operational-space path for
// n = 16 (detail/task_fixed_decl.hpp says why one joint count per file).
#include "dynamics/detail/task_fixed.hpp"

TANDEM_TASK_FIXED_INSTANCE(16, 3);
TANDEM_TASK_FIXED_INSTANCE(16, 6);
