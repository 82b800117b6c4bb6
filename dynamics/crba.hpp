#pragma once
// Composite-rigid-body algorithm for the joint-space inertia matrix (THEORY.md 2.3).
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics {

/// ws.A = A(q) (n×n, symmetric, armature on the diagonal). RT-safe.
[[nodiscard]] Status crba(const Model& model, Workspace& ws, VecXRef q) noexcept;

}  // namespace tandem::dynamics
