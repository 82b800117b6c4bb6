#pragma once
// Forward kinematics (THEORY.md 2.8): pose of every body in W.
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics {

/// Fills ws.T_parent_body and ws.T_world_body for q (dim n). RT-safe.
[[nodiscard]] Status forward_kinematics(const Model& model, Workspace& ws, VecXRef q) noexcept;

/// W_T_E of an operational frame from the kinematics in ws (call forward_kinematics first). RT-safe.
[[nodiscard]] Transform frame_pose(const Workspace& ws, const OpFrame& frame) noexcept;

}  // namespace tandem::dynamics
