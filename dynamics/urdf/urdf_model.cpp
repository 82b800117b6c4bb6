#include "dynamics/urdf/urdf_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace tandem::dynamics {
namespace {

/// Collects urdfdom's error messages so the ModelError can say why parsing failed.
class CaptureErrors : public console_bridge::OutputHandler {
 public:
  CaptureErrors() { console_bridge::useOutputHandler(this); }
  ~CaptureErrors() override { console_bridge::restorePreviousOutputHandler(); }
  CaptureErrors(const CaptureErrors&) = delete;
  CaptureErrors& operator=(const CaptureErrors&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) text_ += (text_.empty() ? "" : "; ") + text;
  }
  [[nodiscard]] const std::string& text() const { return text_; }

 private:
  std::string text_;
};

Transform to_transform(const urdf::Pose& pose) {
  Transform T;
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  T.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  T.p = Vec3(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

[[noreturn]] void fail(const std::string& source, const std::string& element, const std::string& reason) {
  throw ModelError(source + ": " + element + ": " + reason);
}

/// Inertia of a link in its own frame; massless if it has no <inertial>.
Inertia link_inertia(const urdf::Link& link, const std::string& source) {
  if (!link.inertial) return {};
  const urdf::Inertial& in = *link.inertial;
  const std::string element = "link '" + link.name + "' <inertial>";
  if (!(in.mass > 0.0) || !std::isfinite(in.mass)) {
    fail(source, element,
         "mass " + std::to_string(in.mass) +
             " is not positive (allowed: > 0 kg; omit <inertial> for a massless link)");
  }
  Mat3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) fail(source, element, "inertia is not finite");
  if (I.isZero(0.0)) fail(source, element, "inertia is zero (allowed: positive definite tensor)");
  const double lmin = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues()[0];
  if (!(lmin > 0.0)) {
    std::ostringstream os;
    os << "inertia is not positive definite (smallest principal moment " << lmin
       << " kg m2; allowed: positive definite tensor)";
    fail(source, element, os.str());
  }
  const Transform T = to_transform(in.origin);  // COM frame in the link frame
  return Inertia::from_com(in.mass, T.p, T.R * I * T.R.transpose());
}

/// Loops: urdfdom reports them only as "no unique root"; find the joints that form one.
void check_loops(const std::string& xml, const std::string& source) {
  // A cheap scan of <joint> parent/child pairs, independent of urdfdom.
  std::map<std::string, std::string> parent_of;
  std::size_t pos = 0;
  while ((pos = xml.find("<joint", pos)) != std::string::npos) {
    const std::size_t end = xml.find("</joint>", pos);
    if (end == std::string::npos) break;
    const std::string body = xml.substr(pos, end - pos);
    auto attr = [&](const std::string& tag) -> std::string {
      const std::size_t t = body.find("<" + tag);
      if (t == std::string::npos) return {};
      const std::size_t l = body.find("link=\"", t);
      if (l == std::string::npos) return {};
      const std::size_t e = body.find('"', l + 6);
      return body.substr(l + 6, e - l - 6);
    };
    const std::size_t n = body.find("name=\"");
    const std::string name = n == std::string::npos ? "?" : body.substr(n + 6, body.find('"', n + 6) - n - 6);
    const std::string parent = attr("parent");
    const std::string child = attr("child");
    if (!child.empty() && parent_of.count(child) != 0) {
      fail(source, "joint '" + name + "'",
           "link '" + child + "' has a second parent (kinematic loop; allowed: a tree)");
    }
    if (!child.empty()) parent_of[child] = parent;
    pos = end;
  }
  for (const auto& [child, parent] : parent_of) {
    std::set<std::string> seen{child};
    std::string at = parent;
    while (parent_of.count(at) != 0) {
      if (!seen.insert(at).second) fail(source, "link '" + child + "'", "kinematic loop (allowed: a tree)");
      at = parent_of[at];
    }
    if (at == child) fail(source, "link '" + child + "'", "kinematic loop (allowed: a tree)");
  }
}

void add_subtree(const urdf::Link& link, ModelBuilder& builder, const std::string& source) {
  for (const urdf::JointSharedPtr& jp : link.child_joints) {
    const urdf::Joint& j = *jp;
    urdf::LinkSharedPtr child_link;
    for (const urdf::LinkSharedPtr& c : link.child_links) {
      if (c->name == j.child_link_name) child_link = c;
    }
    if (!child_link)
      fail(source, "joint '" + j.name + "'", "child link '" + j.child_link_name + "' not found");
    const Inertia I = link_inertia(*child_link, source);
    const Transform X_T = to_transform(j.parent_to_joint_origin_transform);
    const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    const double inf = std::numeric_limits<double>::infinity();
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::PRISMATIC: {
        if (!j.limits) fail(source, "joint '" + j.name + "'", "missing <limit>");
        builder.add_joint(j.name,
                          j.type == urdf::Joint::REVOLUTE ? JointType::kRevolute : JointType::kPrismatic,
                          link.name, child_link->name, X_T, axis, j.limits->lower, j.limits->upper, I);
        break;
      }
      case urdf::Joint::CONTINUOUS:
        builder.add_joint(j.name, JointType::kRevolute, link.name, child_link->name, X_T, axis, -inf, inf, I);
        break;
      case urdf::Joint::FIXED:
        builder.add_fixed(j.name, link.name, child_link->name, X_T, I);
        break;
      default: {
        static const char* const kNames[] = {"unknown",  "revolute", "continuous", "prismatic",
                                             "floating", "planar",   "fixed"};
        const auto t = static_cast<std::size_t>(j.type);
        fail(source, "joint '" + j.name + "'",
             std::string("type '") + (t < 7 ? kNames[t] : "?") +
                 "' is not supported (allowed: revolute, continuous, prismatic, fixed)");
      }
    }
    add_subtree(*child_link, builder, source);
  }
}

}  // namespace

Model urdf_model_from_string(const std::string& xml, const std::string& source, const ModelOptions& options) {
  check_loops(xml, source);
  urdf::ModelInterfaceSharedPtr urdf;
  {
    CaptureErrors errors;
    urdf = urdf::parseURDF(xml);
    if (!urdf) {
      fail(source, "<robot>",
           "malformed URDF (" +
               (errors.text().empty() ? std::string("urdfdom could not parse it") : errors.text()) + ")");
    }
  }
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) fail(source, "<robot>", "no root link");
  if (root->inertial) {
    // The root link is the world; its mass never moves. Validate it all the same.
    (void)link_inertia(*root, source);
  }
  ModelBuilder builder(source, root->name);
  add_subtree(*root, builder, source);
  return std::move(builder).finish(options);
}

Model load_urdf_model(const std::string& path, const ModelOptions& options) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": <file>: cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return urdf_model_from_string(text.str(), path, options);
}

}  // namespace tandem::dynamics
