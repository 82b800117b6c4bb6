#pragma once
// Effective inertia along a task direction (THEORY.md 5): σ_w = 1 / (ŵᵀ M ŵ)
// with M = S Λ⁻¹ S the ℓ-scaled inverse inertia of 3.3 and ŵ = w/|w|, so σ_w is
// in kg for every direction (pure linear w: kg; pure angular w: inertia / ℓ²).
#include "dynamics/spatial/types.hpp"

namespace tandem::dynamics {

/// w: m-vector (m = rows of M_scaled), non-zero. Returns +inf if ŵᵀ M ŵ <= 0. RT-safe.
[[nodiscard]] double sigma_w(const MatT& M_scaled, const VecT& w) noexcept;

}  // namespace tandem::dynamics
