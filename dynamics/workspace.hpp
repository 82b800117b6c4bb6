#pragma once
// dynamics::Workspace: every temporary and result of the algorithms for one
// Model (STYLE.md 1). Constructed once per model and thread; after that no
// algorithm allocates (storage is fixed-size, see spatial/types.hpp).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>

#include "dynamics/model.hpp"

namespace tandem::dynamics {

/// Operational-space quantities of one task (THEORY.md 3.1, 3.3), m = 6 (pose,
/// angular first) or 3 (position only). All world-aligned at the operational point P.
struct TaskSpace {
  int m = 0;
  MatTX J;              ///< m×n task Jacobian
  VecT Jdot_qdot;       ///< m, classical bias acceleration
  MatT Lambda_inv;      ///< J A^-1 J^T
  MatT Lambda;          ///< (damped) inverse of Lambda_inv
  MatXT Jbar;           ///< A^-1 J^T Λ
  MatX N;               ///< I - J̄ J, only after null_space_projector()
  VecT mu;              ///< J̄^T b - Λ J̇q̇
  VecT p;               ///< J̄^T g
  double m_min = 0.0;   ///< smallest eigenvalue of the ℓ-scaled Λ⁻¹ (1/kg)
  bool damped = false;  ///< some direction had m_k < ε
  // scratch (the general path)
  MatXT Y;
  MatT M_scaled;
  // The full spectrum is computed only where it is used (THEORY.md 3.3 step 5
  // with some m_k < ε); on the fixed-size paths (6/9-DOF robots, 6-joint
  // arms) away from the cap only m_k[0] = m_min is set, the rest is NaN.
  MatT U;    ///< eigenvectors of M_scaled (columns)
  VecT m_k;  ///< eigenvalues of M_scaled, ascending (1/kg)
  // Fixed-size solvers are markedly faster than the dynamic-size one.
  Eigen::SelfAdjointEigenSolver<Mat6> eig6;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig3;
  void resize(int task_dim, int n);
};

struct Workspace {
  explicit Workspace(const Model& model);

  int n = 0;
  // forward kinematics
  std::array<Transform, kMaxDof> T_parent_body{};  ///< λ_T_i at q, i.e. Plücker iX_λ
  std::array<Transform, kMaxDof> T_world_body{};
  Transform T_world_frame;  ///< pose of the last operational frame used
  // recursive passes
  std::array<Vec6, kMaxDof> v{};        ///< body spatial velocity, body coordinates
  std::array<Vec6, kMaxDof> a{};        ///< body spatial acceleration
  std::array<Vec6, kMaxDof> f{};        ///< body force
  std::array<Inertia, kMaxDof> Ic{};    ///< composite inertia of the subtree of i, in W (crba)
  std::array<Vec6, kMaxDof> S_world{};  ///< motion subspace of joint i in W at the world origin (crba)
  // joint-space results
  VecX tau;              ///< rnea()
  VecX g;                ///< gravity forces
  VecX bg;               ///< b + g
  VecX b;                ///< Coriolis/centrifugal forces
  MatX A;                ///< joint-space inertia incl. armature
  Eigen::LLT<MatX> llt;  ///< of A, op-space path for n other than 6 and 9 only (those use fixed-size code)
  Mat6X J;               ///< 6×n frame Jacobian, world-aligned at P, angular rows first
  Vec6 Jdot_qdot;        ///< 6, classical
  // operational space
  TaskSpace task;  ///< last operational_space() call
  TaskSpace arm;   ///< arm alone (base locked), arm_inverse_inertia()
  MatX A_arm;
  Eigen::LLT<MatX> llt_arm;
  // O(n) recursive Λ⁻¹ scratch
  std::array<Mat6, kMaxDof> IA{};
  std::array<Vec6, kMaxDof> U{};
  std::array<double, kMaxDof> D_inv{};
  std::array<Mat6, kMaxDof> Phi{};
  std::array<Mat6, kMaxDof> Psi{};
  Mat6 Lambda_inv_recursive;  ///< lambda_inv_recursive()
};

}  // namespace tandem::dynamics
