#pragma once
// Frame Jacobian J (THEORY.md 2.4) and bias acceleration J̇q̇ (2.5), both
// world-aligned at the operational point P, angular rows first.
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics {

/// ws.J (6×n) and ws.T_world_frame for q. RT-safe.
[[nodiscard]] Status frame_jacobian(const Model& model, Workspace& ws, const OpFrame& frame,
                                    VecXRef q) noexcept;

/// ws.Jdot_qdot = J̇ q̇ = [α; a_P + ω × v_P] with q̈ = 0, gravity off. RT-safe.
[[nodiscard]] Status frame_jdot_qdot(const Model& model, Workspace& ws, const OpFrame& frame, VecXRef q,
                                     VecXRef qd) noexcept;

}  // namespace tandem::dynamics
