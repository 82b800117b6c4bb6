// tandem-dyn: evaluates the dynamics model at one state and prints one JSON
// object (issue 3). Usage errors, bad numbers, unknown links and bad URDFs give
// a one-line message on stderr and exit status 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

#include "apps/tandem-dyn/json_out.hpp"
#include "dynamics/crba.hpp"
#include "dynamics/op_space.hpp"
#include "dynamics/rnea.hpp"
#include "dynamics/sigma.hpp"
#include "dynamics/urdf/urdf_model.hpp"
#include "schema/parse.hpp"

namespace {

using tandem::schema::UsageError;
namespace dyn = tandem::dynamics;

/// THEORY.md 8.3 reflected rotor inertias J_m G² of PUMA joints 1..6 (kg m²),
/// the default armature of joints named joint1..joint6.
constexpr double kPumaArmature[6] = {0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941};

std::vector<double> default_armature(const dyn::Model& probe) {
  std::vector<double> a(static_cast<std::size_t>(probe.n), 0.0);
  for (int i = 0; i < 6; ++i) {
    const int j = probe.joint_index("joint" + std::to_string(i + 1));
    if (j >= 0) a[static_cast<std::size_t>(j)] = kPumaArmature[i];
  }
  return a;
}

Eigen::VectorXd to_vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

int run(int argc, char** argv) {
  CLI::App app{
      "tandem-dyn: evaluate A, b, g, tau, J, Jdot_qdot and the operational-space quantities at one state"};
  std::string urdf, frame_link, offset_s, q_s, qd_s, qdd_s, w_s, arm_from, armature_s, task_s = "pose";
  bool json = false;
  double cap_kg = 0.0, length_m = 0.5;
  app.add_option("--urdf", urdf, "robot description (URDF)")->required();
  app.add_option("--frame", frame_link, "link carrying the operational frame")->required();
  app.add_option("--offset", offset_s, "operational point in link coordinates, x,y,z (m)");
  app.add_option("--q", q_s, "joint positions, n comma-separated values (rad, m)")->required();
  app.add_option("--qd", qd_s, "joint velocities, n values")->required();
  app.add_option("--qdd", qdd_s, "joint accelerations for tau, n values (default 0)");
  app.add_option("--w", w_s, "task direction for sigma_w, 6 values angular first (default 0,0,0,1,0,0)");
  app.add_option("--arm-from", arm_from,
                 "first joint of the arm for sigma_w_arm (default joint1 if present)");
  app.add_option(
      "--armature", armature_s,
      "reflected rotor inertia per joint, n values or one value for all (default: THEORY.md 8.3 for "
      "joint1..joint6, 0 for the others)");
  app.add_option("--task", task_s, "pose (6-D, default) or position (3-D)");
  app.add_option("--mass-cap", cap_kg, "effective-mass cap M_max (kg; default 10 x robot mass)");
  app.add_option("--length-scale", length_m, "characteristic length l (m; default 0.5)");
  app.add_flag("--json", json, "print JSON (the only output format)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    throw tandem::schema::UsageError(e.what());
  }
  if (task_s != "pose" && task_s != "position")
    throw tandem::schema::UsageError("--task: '" + task_s + "' (allowed: pose, position)");
  const bool pose = task_s == "pose";

  const dyn::Model probe = dyn::load_urdf_model(urdf);
  const auto n = static_cast<std::size_t>(probe.n);
  dyn::ModelOptions opt;
  opt.effective_mass_cap_kg = cap_kg;
  opt.length_scale_m = length_m;
  if (armature_s.empty()) {
    opt.armature = default_armature(probe);
  } else {
    opt.armature = tandem::schema::parse_doubles(armature_s, "--armature");
    if (opt.armature.size() == 1) opt.armature.assign(n, opt.armature[0]);
    if (opt.armature.size() != n) {
      throw tandem::schema::UsageError("--armature: " + std::to_string(opt.armature.size()) +
                                       " values (expected 1 or " + std::to_string(n) + ")");
    }
  }
  const dyn::Model model = dyn::load_urdf_model(urdf, opt);
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  if (!offset_s.empty()) offset = to_vec(tandem::schema::parse_doubles(offset_s, "--offset", 3));
  const dyn::OpFrame frame = model.frame(frame_link, offset);
  if (frame.body < 0)
    throw tandem::schema::UsageError("--frame: link '" + frame_link +
                                     "' is fixed to the world (no Jacobian)");
  const Eigen::VectorXd q = to_vec(tandem::schema::parse_doubles(q_s, "--q", n));
  const Eigen::VectorXd qd = to_vec(tandem::schema::parse_doubles(qd_s, "--qd", n));
  const Eigen::VectorXd qdd = qdd_s.empty() ? Eigen::VectorXd::Zero(model.n)
                                            : to_vec(tandem::schema::parse_doubles(qdd_s, "--qdd", n));
  const std::size_t m = pose ? 6 : 3;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
  if (w_s.empty()) {
    w[static_cast<Eigen::Index>(m) - 3] = 1.0;
  } else {
    w = to_vec(tandem::schema::parse_doubles(w_s, "--w", m));
    if (w.norm() == 0.0) throw tandem::schema::UsageError("--w: the direction is zero");
  }
  int first_arm = -1;
  if (!arm_from.empty()) {
    first_arm = model.joint_index(arm_from);
    if (first_arm < 0) throw tandem::schema::UsageError("--arm-from: no joint '" + arm_from + "'");
  } else {
    first_arm = model.joint_index("joint1");
  }

  dyn::Workspace ws(model);
  auto require = [](dyn::Status s, const char* what) {
    if (s != dyn::Status::kOk) throw tandem::schema::UsageError(std::string(what) + ": " + dyn::to_string(s));
  };
  require(dyn::rnea(model, ws, q, qd, qdd), "rnea");
  const Eigen::VectorXd tau = ws.tau;
  require(dyn::operational_space(model, ws, frame, q, qd, pose ? dyn::Task::kPose : dyn::Task::kPosition),
          "operational space");
  dyn::TaskSpace& t = ws.task;
  const dyn::VecT wt = w;

  tandem::apps::dyn::JsonObject out;
  out.text("convention",
           "6-vectors angular first [omega; v] / [moment; force]; J, Jdot_qdot, Lambda, mu, p world-aligned "
           "at the "
           "operational point P; matrices as arrays of rows; SI units; gravity (0, 0, -9.81)");
  out.text("urdf", urdf);
  out.text("frame", frame_link);
  out.vector("offset", offset);
  out.text("task", task_s);
  out.strings("joints", model.joint_names);
  out.vector("q", q);
  out.vector("qd", qd);
  out.vector("qdd", qdd);
  out.vector("armature", to_vec(opt.armature));
  out.vector("p_world_frame", ws.T_world_frame.p);
  out.matrix("R_world_frame", ws.T_world_frame.R);
  out.matrix("A", ws.A);
  out.vector("b", ws.b);
  out.vector("g", ws.g);
  out.vector("tau", tau);
  out.matrix("J", ws.J);
  out.vector("Jdot_qdot", ws.Jdot_qdot);
  out.matrix("Lambda", t.Lambda);
  out.matrix("Lambda_inv", t.Lambda_inv);
  out.vector("mu", t.mu);
  out.vector("p", t.p);
  out.matrix("Jbar", t.Jbar);
  dyn::null_space_projector(t);
  out.matrix("N", t.N);
  out.vector("w", w);
  out.number("sigma_w", dyn::sigma_w(t.M_scaled, wt));
  if (first_arm >= 0 && first_arm < model.n) {
    require(dyn::arm_inverse_inertia(model, ws, first_arm), "arm inverse inertia");
    out.number("sigma_w_arm", dyn::sigma_w(ws.arm.M_scaled, wt));
    out.text("arm_from", model.joint_names[static_cast<std::size_t>(first_arm)]);
  } else {
    out.null("sigma_w_arm");
  }
  out.number("min_inverse_effective_mass", t.m_min);
  out.number("effective_mass_cap_kg", model.effective_mass_cap_kg);
  out.number("length_scale_m", model.length_scale_m);
  out.boolean("damped", t.damped);
  std::fputs(out.str().c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    std::fprintf(stderr, "tandem-dyn: %s\n", msg.c_str());
    return 2;
  }
}
