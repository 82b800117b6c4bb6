#pragma once
// Operational-space quantities (THEORY.md 3.1, 3.3): Λ⁻¹ = J A⁻¹ Jᵀ via the
// Cholesky factor of A, Λ by the length-scaled eigen-decomposition with the
// absolute effective-mass cap, J̄, μ, p and N = I − J̄ J.
#include "dynamics/status.hpp"
#include "dynamics/workspace.hpp"

namespace tandem::dynamics {

enum class Task : std::uint8_t {
  kPose,      ///< 6-D: [ω; ṗ], angular first
  kPosition,  ///< 3-D: ṗ only (rows 3..5 of J)
};

/// The whole 1 kHz bundle: ws.A, ws.b, ws.g, ws.bg, ws.J, ws.Jdot_qdot and the
/// task quantities in ws.task (Λ⁻¹, Λ, J̄, μ, p, m_min; N only on request,
/// null_space_projector()), for the operational frame at (q, q̇). RT-safe.
[[nodiscard]] Status operational_space(const Model& model, Workspace& ws, const OpFrame& frame, VecXRef q,
                                       VecXRef qd, Task task = Task::kPose) noexcept;

/// N = I − J̄ J of the task quantities in t (from its J̄ and J), into t.N:
/// n² m multiply-adds. The 1 kHz cycle does not form it: Nᵀ Γ₀ = Γ₀ − Jᵀ(J̄ᵀ Γ₀)
/// costs 2 n m (control::task_torque). RT-safe.
void null_space_projector(TaskSpace& t) noexcept;

/// Task quantities from an already factorized A (llt), the task Jacobian and
/// bias in out.J / out.Jdot_qdot, and b, g: THEORY.md 3.3 steps 2–6. `scale`
/// is ℓ for a 6-D task (angular rows scaled) and 1 for a 3-D one. RT-safe.
[[nodiscard]] Status task_quantities(const Eigen::LLT<MatX>& llt, const VecX& b, const VecX& g,
                                     double length_scale_m, double effective_mass_cap_kg,
                                     TaskSpace& out) noexcept;

/// Λ_m⁻¹ of the arm alone (joints first_arm_joint..n-1, the others locked) at
/// the state of the last operational_space() call, into ws.arm (Lambda_inv,
/// M_scaled, m_min; no Λ; the spectrum m_k, U only for arms of other than 6
/// joints, which take the general path). RT-safe.
[[nodiscard]] Status arm_inverse_inertia(const Model& model, Workspace& ws, int first_arm_joint) noexcept;

/// Damped inverse of one inverse effective mass (THEORY.md 3.3 step 5):
/// 1/m for m ≥ ε, m/ε² below. RT-safe.
[[nodiscard]] inline double damped_inverse(double m, double eps) noexcept {
  if (m >= eps) return 1.0 / m;
  return m > 0.0 ? m / (eps * eps) : 0.0;
}

}  // namespace tandem::dynamics
