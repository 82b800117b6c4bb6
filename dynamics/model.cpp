#include "dynamics/model.hpp"

#include <cmath>
#include <utility>

namespace tandem::dynamics {

int Model::joint_index(const std::string& name) const noexcept {
  for (int i = 0; i < n; ++i) {
    if (joint_names[static_cast<std::size_t>(i)] == name) return i;
  }
  return -1;
}

OpFrame Model::frame(const std::string& link, const Vec3& offset_link) const {
  for (const LinkFrame& l : links) {
    if (l.name == link) {
      Transform offset;
      offset.p = offset_link;
      return {l.body, l.T_body_link * offset};
    }
  }
  std::string known;
  for (const LinkFrame& l : links) known += (known.empty() ? "" : ", ") + l.name;
  throw ModelError(source + ": link '" + link + "': no such link (allowed: " + known + ")");
}

ModelBuilder::ModelBuilder(std::string source, std::string root_link) {
  model_.source = std::move(source);
  model_.links.push_back({std::move(root_link), -1, Transform::identity()});
}

void ModelBuilder::fail_(const std::string& element, const std::string& reason) const {
  throw ModelError(model_.source + ": " + element + ": " + reason);
}

const LinkFrame& ModelBuilder::link_(const std::string& name, const std::string& element) const {
  for (const LinkFrame& l : model_.links) {
    if (l.name == name) return l;
  }
  fail_(element, "parent link '" + name + "' is not (yet) connected to the root");
}

void ModelBuilder::add_joint(const std::string& joint_name, JointType type, const std::string& parent_link,
                             const std::string& child_link, const Transform& T_parent_joint, const Vec3& axis,
                             double q_min, double q_max, const Inertia& inertia_child) {
  const std::string element = "joint '" + joint_name + "'";
  if (model_.n >= kMaxDof) {
    fail_(element, "more moving joints than the compile-time maximum (allowed: at most " +
                       std::to_string(kMaxDof) + ")");
  }
  const double axis_norm = axis.norm();
  if (!(axis_norm > 1e-9) || !std::isfinite(axis_norm)) fail_(element, "joint axis is zero or not finite");
  if (q_min > q_max) fail_(element, "lower limit is above the upper limit");
  for (const LinkFrame& l : model_.links) {
    if (l.name == child_link) fail_(element, "child link '" + child_link + "' already has a parent (loop)");
  }
  const LinkFrame parent = link_(parent_link, element);
  const auto i = static_cast<std::size_t>(model_.n);
  // The joint frame is placed relative to the parent *body*: a parent link that is
  // itself fixed to a body contributes its offset.
  model_.parent[i] = parent.body;
  model_.type[i] = type;
  model_.axis[i] = axis / axis_norm;
  model_.axis_is_z[i] = model_.axis[i] == Vec3::UnitZ();
  model_.T_parent_joint[i] = parent.T_body_link * T_parent_joint;
  model_.inertia[i] = inertia_child;
  model_.q_min[i] = q_min;
  model_.q_max[i] = q_max;
  model_.support[i] =
      (parent.body >= 0 ? model_.support[static_cast<std::size_t>(parent.body)] : 0u) | (1u << i);
  model_.joint_names.push_back(joint_name);
  model_.body_names.push_back(child_link);
  model_.links.push_back({child_link, model_.n, Transform::identity()});
  ++model_.n;
}

void ModelBuilder::add_fixed(const std::string& joint_name, const std::string& parent_link,
                             const std::string& child_link, const Transform& T_parent_child,
                             const Inertia& inertia_child) {
  const std::string element = "joint '" + joint_name + "'";
  for (const LinkFrame& l : model_.links) {
    if (l.name == child_link) fail_(element, "child link '" + child_link + "' already has a parent (loop)");
  }
  const LinkFrame parent = link_(parent_link, element);
  const Transform T_body_child = parent.T_body_link * T_parent_child;
  if (parent.body >= 0) {
    model_.inertia[static_cast<std::size_t>(parent.body)] += inertia_child.to_parent(T_body_child);
  }
  model_.links.push_back({child_link, parent.body, T_body_child});
}

Model ModelBuilder::finish(const ModelOptions& options) && {
  Model& m = model_;
  const auto n = static_cast<std::size_t>(m.n);
  if (!options.armature.empty() && options.armature.size() != n) {
    fail_("armature", "has " + std::to_string(options.armature.size()) + " values for " + std::to_string(n) +
                          " moving joints");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double a = options.armature.empty() ? 0.0 : options.armature[i];
    if (!(a >= 0.0) || !std::isfinite(a))
      fail_("armature", "value for joint '" + m.joint_names[i] + "' is negative");
    m.armature[i] = a;
  }
  // A(q) is positive definite only if every joint moves some mass (THEORY.md 1.4).
  std::array<double, kMaxDof> subtree_mass{};
  for (std::size_t i = n; i-- > 0;) {
    subtree_mass[i] += m.inertia[i].m;
    if (m.parent[i] >= 0) subtree_mass[static_cast<std::size_t>(m.parent[i])] += subtree_mass[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(subtree_mass[i] > 0.0) && !(m.armature[i] > 0.0)) {
      fail_("joint '" + m.joint_names[i] + "'", "moves no mass (the inertia matrix would be singular)");
    }
    m.total_mass_kg += m.inertia[i].m;
  }
  if (!(options.length_scale_m > 0.0)) fail_("length_scale_m", "must be positive");
  m.length_scale_m = options.length_scale_m;
  m.effective_mass_cap_kg =
      options.effective_mass_cap_kg > 0.0 ? options.effective_mass_cap_kg : 10.0 * m.total_mass_kg;
  return std::move(m);
}

}  // namespace tandem::dynamics
