#include "dynamics/workspace.hpp"

namespace tandem::dynamics {

void TaskSpace::resize(int task_dim, int n) {
  m = task_dim;
  J.setZero(m, n);
  Jdot_qdot.setZero(m);
  Lambda_inv.setZero(m, m);
  Lambda.setZero(m, m);
  Jbar.setZero(n, m);
  N.setZero(n, n);
  mu.setZero(m);
  p.setZero(m);
  Y.setZero(n, m);
  M_scaled.setZero(m, m);
  U.setZero(m, m);
  m_k.setZero(m);
}

Workspace::Workspace(const Model& model) : n(model.n), llt(model.n), llt_arm(model.n) {
  tau.setZero(n);
  g.setZero(n);
  bg.setZero(n);
  b.setZero(n);
  A.setZero(n, n);
  J.setZero(6, n);
  Jdot_qdot.setZero();
  task.resize(6, n);
  arm.resize(6, n);
  A_arm.setZero(n, n);
  Lambda_inv_recursive.setZero();
}

}  // namespace tandem::dynamics
