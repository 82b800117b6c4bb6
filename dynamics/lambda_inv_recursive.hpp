#pragma once
// O(n) recursive operational-space inverse inertia (THEORY.md 3.4): unit test
// wrenches propagated through articulated-body inertias, without A, its
// factorization or J. Second route to Λ⁻¹ beside the Cholesky one of 3.3.
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics {

/// ws.Lambda_inv_recursive = Λ⁻¹ (6×6, world-aligned at P, angular first) at q,
/// armature included. RT-safe.
[[nodiscard]] Status lambda_inv_recursive(const Model& model, Workspace& ws, const OpFrame& frame,
                                          VecXRef q) noexcept;

}  // namespace tandem::dynamics
