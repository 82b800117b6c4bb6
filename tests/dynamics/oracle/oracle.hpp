#pragma once
// Independent dynamics oracles for tests and benchmarks: Orocos KDL (chain
// built from the urdfdom parse directly, NOT from tandem's Model) and MuJoCo
// (loading the same URDF). The interface passes plain double arrays only:
// this glue is compiled for baseline x86-64 (no -march=native), like Debian's
// KDL and MuJoCo, so no Eigen object crosses the boundary (docs/performance.md).
// Every 6-vector and Jacobian here is converted to tandem's convention:
// angular first, world-aligned at the tip frame origin. Matrices are row-major.
#include <memory>
#include <string>
#include <vector>

namespace tandem::oracle {

class KdlOracle {
 public:
  /// Chain from the URDF root link to `tip_link`. Throws std::runtime_error.
  KdlOracle(const std::string& urdf_path, const std::string& tip_link);
  ~KdlOracle();
  KdlOracle(const KdlOracle&) = delete;
  KdlOracle& operator=(const KdlOracle&) = delete;

  [[nodiscard]] int dof() const;
  [[nodiscard]] std::vector<std::string> joint_names() const;         ///< chain order
  void mass_matrix(const double* q, double* A) const;                 ///< n×n
  void coriolis(const double* q, const double* qd, double* b) const;  ///< C(q,q̇) q̇
  void gravity(const double* q, double* g) const;
  void inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau) const;
  void jacobian(const double* q, double* J) const;                       ///< 6×n
  void jdot_qdot(const double* q, const double* qd, double* out) const;  ///< 6
  /// The op-space bundle assembled from KDL calls (A, C q̇, g, J, J̇q̇) plus the
  /// same Cholesky/eigen linear algebra as THEORY.md 3.3 (Eigen, dynamic size).
  /// Writes Λ (6×6) and μ, p (6). For benchmarks.
  void op_space_bundle(const double* q, const double* qd, double length_scale_m, double mass_cap_kg,
                       double* Lambda, double* mu, double* p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class MujocoOracle {
 public:
  /// Loads the URDF with MuJoCo; `joint_names` gives tandem's joint order.
  MujocoOracle(const std::string& urdf_path, const std::string& tip_body,
               const std::vector<std::string>& joint_names);
  ~MujocoOracle();
  MujocoOracle(const MujocoOracle&) = delete;
  MujocoOracle& operator=(const MujocoOracle&) = delete;

  /// dof_armature per joint (tandem order).
  void set_armature(const double* armature);
  void mass_matrix(const double* q, double* A);                    ///< n×n, armature included
  void bias(const double* q, const double* qd, double* bg);        ///< qfrc_bias = b + g
  void jacobian(const double* q, double* J);                       ///< 6×n at the tip body origin
  void jdot_qdot(const double* q, const double* qd, double* out);  ///< 6, classical
  /// Mass matrix the way MuJoCo's own pipeline computes it (mj_kinematics,
  /// mj_comPos, mj_crb, mj_fullM), without the rest of mj_forward: for benchmarks.
  void mass_matrix_crb(const double* q, double* A);
  /// One mj_rne call (inverse dynamics incl. qfrc_bias) for benchmarks: tau = A q̈ + b + g.
  void inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::oracle
