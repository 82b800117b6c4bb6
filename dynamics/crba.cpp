#include "dynamics/crba.hpp"

#include "dynamics/detail/fixed_n.hpp"
#include "dynamics/detail/passes.hpp"

namespace tandem::dynamics {
namespace detail {

namespace {

/// The body inertia I (body frame) in W, T = W_T_body: Inertia::to_parent with
/// R Ī Rᵀ formed only in its lower triangle (it is symmetric) and inlined.
inline void inertia_to_world(const Inertia& I, const Transform& T, Inertia& out) noexcept {
  const Mat3& R = T.R;
  const Vec3& p = T.p;
  const Vec3 hr = R * I.h;
  const Mat3 RI = R * I.Ibar;
  out.m = I.m;
  out.h = I.m * p + hr;
  // -m p̂p̂ - p̂ĥ - ĥp̂ = (m|p|² + 2 p·h) I3 - (m p + h) pᵀ - p hᵀ, symmetric.
  const double s = I.m * p.squaredNorm() + 2.0 * p.dot(hr);
  for (int c = 0; c < 3; ++c) {
    for (int r = c; r < 3; ++r) {
      const double v = RI.row(r).dot(R.row(c)) - out.h[r] * p[c] - p[r] * hr[c] + (r == c ? s : 0.0);
      out.Ibar(r, c) = v;
      out.Ibar(c, r) = v;
    }
  }
}

/// A_ij = A_ji = S_j · F_i for every j on the path root..i (F_i = Ic_i S_i),
/// zero elsewhere. With n fixed at compile time all n² dots are one unrolled
/// product Sᵀ F, cheaper than 45 strided scalar dots even though it also forms
/// the entries of joints on different branches (masked out).
template <int N>
void assemble_fixed(const Model& model, Workspace& ws, const std::array<Vec6, kMaxDof>& F) noexcept {
  const Eigen::Map<const Eigen::Matrix<double, 6, N>> S(ws.S_world[0].data()), Fm(F[0].data());
  const Eigen::Matrix<double, N, N> P = S.transpose().lazyProduct(Fm);  // P(j, i) = S_j · F_i
  Eigen::Map<Eigen::Matrix<double, N, N>> A(ws.A.data());
  for (int i = 0; i < N; ++i) {
    const std::uint32_t path = model.support[static_cast<std::size_t>(i)];
    for (int j = 0; j <= i; ++j) {
      const double a = (path >> j) & 1u ? P(j, i) : 0.0;
      A(i, j) = a;
      A(j, i) = a;
    }
    A(i, i) += model.armature[static_cast<std::size_t>(i)];
  }
}

void assemble_generic(const Model& model, Workspace& ws, const std::array<Vec6, kMaxDof>& F) noexcept {
  ws.A.setZero(model.n, model.n);
  for (int i = model.n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    ws.A(i, i) = ws.S_world[k].dot(F[k]) + model.armature[k];
    for (int j = model.parent[k]; j >= 0; j = model.parent[static_cast<std::size_t>(j)]) {
      ws.A(i, j) = ws.S_world[static_cast<std::size_t>(j)].dot(F[k]);
      ws.A(j, i) = ws.A(i, j);
    }
  }
}

}  // namespace

void crba_pass(const Model& model, Workspace& ws) noexcept {
  // THEORY.md 2.3 with every quantity in W (as Pinocchio does): the composite
  // inertias then add without transforms, and A_ij = S_jᵀ Ic_i S_i needs no
  // transform of F = Ic_i S_i up the chain.
  const int n = model.n;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (model.inertia[k].is_zero()) {
      ws.Ic[k] = Inertia{};
    } else {
      inertia_to_world(model.inertia[k], ws.T_world_body[k], ws.Ic[k]);
    }
    ws.S_world[k] = world_motion_subspace(model, ws, i);
  }
  std::array<Vec6, kMaxDof> F;
  for (int i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const int par = model.parent[k];
    if (par >= 0) ws.Ic[static_cast<std::size_t>(par)] += ws.Ic[k];
    F[k] = ws.Ic[k] * ws.S_world[k];
  }
  if (!with_fixed_n<1, kMaxDof>(n, [&](auto N) { assemble_fixed<decltype(N)::value>(model, ws, F); }))
    assemble_generic(model, ws, F);
}

}  // namespace detail

Status crba(const Model& model, Workspace& ws, VecXRef q) noexcept {
  if (const Status s = detail::check(model, q); s != Status::kOk) return s;
  detail::kinematics_pass(model, ws, q);
  detail::crba_pass(model, ws);
  return Status::kOk;
}

}  // namespace tandem::dynamics
