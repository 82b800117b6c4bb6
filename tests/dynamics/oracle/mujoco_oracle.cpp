#include <mujoco/mujoco.h>

#include <stdexcept>

#include "tests/dynamics/oracle/oracle.hpp"

namespace tandem::oracle {

struct MujocoOracle::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int body = -1;
  std::vector<int> qadr;  ///< tandem joint i -> qpos address (= dof address for hinge/slide)
  std::vector<double> dense, jacp, jacr;
  int n = 0;
  void set_state(const double* q, const double* qd) {
    for (int i = 0; i < n; ++i) {
      d->qpos[qadr[static_cast<std::size_t>(i)]] = q[i];
      d->qvel[qadr[static_cast<std::size_t>(i)]] = qd != nullptr ? qd[i] : 0.0;
    }
  }
};

MujocoOracle::MujocoOracle(const std::string& urdf_path, const std::string& tip_body,
                           const std::vector<std::string>& joint_names)
    : impl_(std::make_unique<Impl>()) {
  char err[1000] = "";
  impl_->m = mj_loadXML(urdf_path.c_str(), nullptr, err, sizeof err);
  if (impl_->m == nullptr) throw std::runtime_error("MujocoOracle: " + urdf_path + ": " + err);
  impl_->d = mj_makeData(impl_->m);
  impl_->n = static_cast<int>(joint_names.size());
  if (impl_->n != impl_->m->nv) throw std::runtime_error("MujocoOracle: dof mismatch");
  for (const std::string& name : joint_names) {
    const int j = mj_name2id(impl_->m, mjOBJ_JOINT, name.c_str());
    if (j < 0) throw std::runtime_error("MujocoOracle: no joint " + name);
    if (impl_->m->jnt_qposadr[j] != impl_->m->jnt_dofadr[j])
      throw std::runtime_error("MujocoOracle: qpos != dof");
    impl_->qadr.push_back(impl_->m->jnt_dofadr[j]);
  }
  impl_->body = mj_name2id(impl_->m, mjOBJ_BODY, tip_body.c_str());
  if (impl_->body < 0) throw std::runtime_error("MujocoOracle: no body " + tip_body);
  const auto nv = static_cast<std::size_t>(impl_->m->nv);
  impl_->dense.resize(nv * nv);
  impl_->jacp.resize(3 * nv);
  impl_->jacr.resize(3 * nv);
}

MujocoOracle::~MujocoOracle() {
  mj_deleteData(impl_->d);
  mj_deleteModel(impl_->m);
}

void MujocoOracle::set_armature(const double* armature) {
  for (int i = 0; i < impl_->n; ++i)
    impl_->m->dof_armature[impl_->qadr[static_cast<std::size_t>(i)]] = armature[i];
}

void MujocoOracle::mass_matrix(const double* q, double* A) {
  impl_->set_state(q, nullptr);
  mj_forward(impl_->m, impl_->d);
  mj_fullM(impl_->m, impl_->dense.data(), impl_->d->qM);
  const int nv = impl_->m->nv;
  for (int r = 0; r < impl_->n; ++r)
    for (int c = 0; c < impl_->n; ++c)
      A[r * impl_->n + c] = impl_->dense[static_cast<std::size_t>(
          impl_->qadr[static_cast<std::size_t>(r)] * nv + impl_->qadr[static_cast<std::size_t>(c)])];
}

void MujocoOracle::mass_matrix_crb(const double* q, double* A) {
  impl_->set_state(q, nullptr);
  mj_kinematics(impl_->m, impl_->d);
  mj_comPos(impl_->m, impl_->d);
  mj_crb(impl_->m, impl_->d);
  mj_fullM(impl_->m, A, impl_->d->qM);  // MuJoCo dof order (= tandem's for serial chains)
}

void MujocoOracle::bias(const double* q, const double* qd, double* bg) {
  impl_->set_state(q, qd);
  mj_forward(impl_->m, impl_->d);
  for (int i = 0; i < impl_->n; ++i) bg[i] = impl_->d->qfrc_bias[impl_->qadr[static_cast<std::size_t>(i)]];
}

void MujocoOracle::jacobian(const double* q, double* J) {
  impl_->set_state(q, nullptr);
  mj_forward(impl_->m, impl_->d);
  mj_jac(impl_->m, impl_->d, impl_->jacp.data(), impl_->jacr.data(), impl_->d->xpos + 3 * impl_->body,
         impl_->body);
  const int nv = impl_->m->nv;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < impl_->n; ++c) {
      const auto src = static_cast<std::size_t>(r * nv + impl_->qadr[static_cast<std::size_t>(c)]);
      J[r * impl_->n + c] = impl_->jacr[src];
      J[(r + 3) * impl_->n + c] = impl_->jacp[src];
    }
  }
}

void MujocoOracle::jdot_qdot(const double* q, const double* qd, double* out) {
  impl_->set_state(q, qd);
  mj_forward(impl_->m, impl_->d);
  // Bias acceleration: q̈ = 0 and no gravity (mj_rnePostConstraint starts from -gravity).
  mju_zero(impl_->d->qacc, impl_->m->nv);
  mjtNum g[3];
  mju_copy3(g, impl_->m->opt.gravity);
  mju_zero3(impl_->m->opt.gravity);
  mj_rnePostConstraint(impl_->m, impl_->d);
  mju_copy3(impl_->m->opt.gravity, g);
  mj_objectAcceleration(impl_->m, impl_->d, mjOBJ_XBODY, impl_->body, out,
                        0);  // body frame (BODY = COM frame)
}

void MujocoOracle::inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau) {
  impl_->set_state(q, qd);
  for (int i = 0; i < impl_->n; ++i) impl_->d->qacc[impl_->qadr[static_cast<std::size_t>(i)]] = qdd[i];
  mj_kinematics(impl_->m, impl_->d);
  mj_comPos(impl_->m, impl_->d);
  mj_comVel(impl_->m, impl_->d);
  mj_rne(impl_->m, impl_->d, 1, impl_->d->qfrc_inverse);
  for (int i = 0; i < impl_->n; ++i)
    tau[i] = impl_->d->qfrc_inverse[impl_->qadr[static_cast<std::size_t>(i)]];
}

}  // namespace tandem::oracle
