#include <urdf_parser/urdf_parser.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <stdexcept>

#include "tests/dynamics/oracle/oracle.hpp"

namespace tandem::oracle {
namespace {

KDL::Frame to_kdl(const urdf::Pose& p) {
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// Same conversion as ROS kdl_parser (written here: kdl_parser is not a Debian package).
KDL::Joint to_kdl(const urdf::Joint& j) {
  const KDL::Frame F = to_kdl(j.parent_to_joint_origin_transform);
  const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j.name, F.p, F.M * axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, F.p, F.M * axis, KDL::Joint::TransAxis);
    case urdf::Joint::FIXED:
      return KDL::Joint(j.name, KDL::Joint::Fixed);
    default:
      throw std::runtime_error("KdlOracle: unsupported joint " + j.name);
  }
}

KDL::RigidBodyInertia to_kdl(const urdf::InertialSharedPtr& i) {
  if (!i) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame origin = to_kdl(i->origin);
  const KDL::RotationalInertia I(i->ixx, i->iyy, i->izz, i->ixy, i->ixz, i->iyz);
  const KDL::RigidBodyInertia rotated = origin.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(), I);
  return KDL::RigidBodyInertia(i->mass, origin.p, rotated.getRotationalInertia());
}

/// Row-major 6×n in tandem's order (angular rows first) from a KDL Jacobian (linear first).
void jac_to_rows(const KDL::Jacobian& J, double* out) {
  const auto n = static_cast<int>(J.columns());
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < 3; ++r) {
      out[r * n + c] = J(static_cast<unsigned>(r + 3), static_cast<unsigned>(c));
      out[(r + 3) * n + c] = J(static_cast<unsigned>(r), static_cast<unsigned>(c));
    }
  }
}

}  // namespace

struct KdlOracle::Impl {
  KDL::Chain chain;
  std::vector<std::string> names;
  std::unique_ptr<KDL::ChainDynParam> dyn;
  std::unique_ptr<KDL::ChainIdSolver_RNE> rne;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;
  std::unique_ptr<KDL::ChainJntToJacDotSolver> jacdot;
  unsigned n = 0;
  KDL::JntArray arr(const double* x) const {
    KDL::JntArray a(n);
    for (unsigned i = 0; i < n; ++i) a(i) = x[i];
    return a;
  }
};

KdlOracle::KdlOracle(const std::string& urdf_path, const std::string& tip_link)
    : impl_(std::make_unique<Impl>()) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf_path);
  if (!model) throw std::runtime_error("KdlOracle: cannot parse " + urdf_path);
  std::vector<std::string> path;  // tip .. first moving link
  for (std::string name = tip_link;;) {
    const urdf::LinkConstSharedPtr l = model->getLink(name);
    if (!l) throw std::runtime_error("KdlOracle: no link " + name);
    if (!l->parent_joint) break;
    path.push_back(name);
    name = l->parent_joint->parent_link_name;
  }
  if (path.empty()) throw std::runtime_error("KdlOracle: no chain to " + tip_link);
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::LinkConstSharedPtr l = model->getLink(*it);
    const KDL::Frame F = to_kdl(l->parent_joint->parent_to_joint_origin_transform);
    impl_->chain.addSegment(KDL::Segment(l->name, to_kdl(*l->parent_joint), F, to_kdl(l->inertial)));
    if (l->parent_joint->type != urdf::Joint::FIXED) impl_->names.push_back(l->parent_joint->name);
  }
  impl_->n = impl_->chain.getNrOfJoints();
  const KDL::Vector g(0, 0, -9.81);
  impl_->dyn = std::make_unique<KDL::ChainDynParam>(impl_->chain, g);
  impl_->rne = std::make_unique<KDL::ChainIdSolver_RNE>(impl_->chain, g);
  impl_->jac = std::make_unique<KDL::ChainJntToJacSolver>(impl_->chain);
  impl_->jacdot = std::make_unique<KDL::ChainJntToJacDotSolver>(impl_->chain);
  impl_->jacdot->setHybridRepresentation();
}

KdlOracle::~KdlOracle() = default;

int KdlOracle::dof() const {
  return static_cast<int>(impl_->n);
}
std::vector<std::string> KdlOracle::joint_names() const {
  return impl_->names;
}

void KdlOracle::mass_matrix(const double* q, double* A) const {
  KDL::JntSpaceInertiaMatrix M(static_cast<int>(impl_->n));
  impl_->dyn->JntToMass(impl_->arr(q), M);
  for (unsigned r = 0; r < impl_->n; ++r)
    for (unsigned c = 0; c < impl_->n; ++c) A[r * impl_->n + c] = M(r, c);
}

void KdlOracle::coriolis(const double* q, const double* qd, double* b) const {
  KDL::JntArray out(impl_->n);
  impl_->dyn->JntToCoriolis(impl_->arr(q), impl_->arr(qd), out);
  for (unsigned i = 0; i < impl_->n; ++i) b[i] = out(i);
}

void KdlOracle::gravity(const double* q, double* g) const {
  KDL::JntArray out(impl_->n);
  impl_->dyn->JntToGravity(impl_->arr(q), out);
  for (unsigned i = 0; i < impl_->n; ++i) g[i] = out(i);
}

void KdlOracle::inverse_dynamics(const double* q, const double* qd, const double* qdd, double* tau) const {
  KDL::JntArray out(impl_->n);
  const KDL::Wrenches f_ext(impl_->chain.getNrOfSegments(), KDL::Wrench::Zero());
  if (impl_->rne->CartToJnt(impl_->arr(q), impl_->arr(qd), impl_->arr(qdd), f_ext, out) < 0) {
    throw std::runtime_error("KdlOracle: RNE failed");
  }
  for (unsigned i = 0; i < impl_->n; ++i) tau[i] = out(i);
}

void KdlOracle::jacobian(const double* q, double* J) const {
  KDL::Jacobian jac(impl_->n);
  impl_->jac->JntToJac(impl_->arr(q), jac);
  jac_to_rows(jac, J);
}

void KdlOracle::jdot_qdot(const double* q, const double* qd, double* out) const {
  KDL::Twist t;
  impl_->jacdot->JntToJacDot(KDL::JntArrayVel(impl_->arr(q), impl_->arr(qd)), t);
  for (unsigned i = 0; i < 3; ++i) {
    out[i] = t.rot(static_cast<int>(i));
    out[i + 3] = t.vel(static_cast<int>(i));
  }
}

void KdlOracle::op_space_bundle(const double* q, const double* qd, double length_scale_m, double mass_cap_kg,
                                double* Lambda, double* mu, double* p) const {
  const unsigned n = impl_->n;
  const KDL::JntArray kq = impl_->arr(q);
  const KDL::JntArray kqd = impl_->arr(qd);
  KDL::JntSpaceInertiaMatrix M(static_cast<int>(n));
  KDL::JntArray c(n), g(n);
  KDL::Jacobian jac(n);
  KDL::Twist jd;
  impl_->dyn->JntToMass(kq, M);
  impl_->dyn->JntToCoriolis(kq, kqd, c);
  impl_->dyn->JntToGravity(kq, g);
  impl_->jac->JntToJac(kq, jac);
  impl_->jacdot->JntToJacDot(KDL::JntArrayVel(kq, kqd), jd);
  Eigen::MatrixXd J(6, n);
  J.topRows(3) = jac.data.bottomRows(3);
  J.bottomRows(3) = jac.data.topRows(3);
  Eigen::VectorXd jdqd(6);
  jdqd << jd.rot.x(), jd.rot.y(), jd.rot.z(), jd.vel.x(), jd.vel.y(), jd.vel.z();
  const Eigen::LLT<Eigen::MatrixXd> llt(M.data);
  const Eigen::MatrixXd Y = llt.matrixL().solve(J.transpose());
  Eigen::MatrixXd Li = Y.transpose() * Y;
  Eigen::VectorXd s = Eigen::VectorXd::Ones(6);
  s.head(3).setConstant(length_scale_m);
  const Eigen::MatrixXd Ms = s.asDiagonal() * Li * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Ms);
  const double eps = 1.0 / mass_cap_kg;
  Eigen::VectorXd h(6);
  for (int k = 0; k < 6; ++k) {
    const double m = eig.eigenvalues()[k];
    h[k] = m >= eps ? 1.0 / m : (m > 0 ? m / (eps * eps) : 0.0);
  }
  const Eigen::MatrixXd L =
      s.asDiagonal() * eig.eigenvectors() * h.asDiagonal() * eig.eigenvectors().transpose() * s.asDiagonal();
  const Eigen::MatrixXd Jbar = llt.matrixU().solve(Y * L);
  const Eigen::VectorXd vmu = Jbar.transpose() * c.data - L * jdqd;
  const Eigen::VectorXd vp = Jbar.transpose() * g.data;
  for (int r = 0; r < 6; ++r) {
    mu[r] = vmu[r];
    p[r] = vp[r];
    for (int cc = 0; cc < 6; ++cc) Lambda[r * 6 + cc] = L(r, cc);
  }
}

}  // namespace tandem::oracle
