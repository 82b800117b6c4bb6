#pragma once
// Recursive Newton–Euler inverse dynamics, O(n) (THEORY.md 2.2).
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics {

enum class Gravity : std::uint8_t { kOff, kOn };

/// ws.tau = A q̈ + b + g (gravity on) or A q̈ + b (off); armature included
/// (A_ii q̈_i term). All inputs dim n. RT-safe.
[[nodiscard]] Status rnea(const Model& model, Workspace& ws, VecXRef q, VecXRef qd, VecXRef qdd,
                          Gravity gravity = Gravity::kOn) noexcept;

/// ws.g = g(q), ws.b = b(q, q̇), ws.bg = b + g. RT-safe.
[[nodiscard]] Status bias_and_gravity(const Model& model, Workspace& ws, VecXRef q, VecXRef qd) noexcept;

/// ws.g = g(q) only. RT-safe.
[[nodiscard]] Status gravity_forces(const Model& model, Workspace& ws, VecXRef q) noexcept;

}  // namespace tandem::dynamics
