#include "sim/team_plant.hpp"

#include <mujoco/mujoco.h>
#include <tinyxml.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>

namespace tandem::sim {
namespace {

constexpr const char* kRoot = "world_frame";
constexpr const char* kObject = "team_object";

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot read " + what);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

std::string prefixed(const std::string& member, const char* name) {
  return std::string(name) == kRoot ? std::string(kRoot) : member + "_" + name;
}

// The MJCF MuJoCo made of the last model it loaded (URDF has no equality
// constraints; the welds are added to this).
std::string last_xml_as_mjcf(const mjModel* m, const std::string& scene) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "tandem-team-XXXXXX.xml").string();
  const int fd = ::mkstemps(tmpl.data(), 4);
  if (fd < 0) throw SceneError("team scene '" + scene + "': no temporary file for the MJCF");
  ::close(fd);
  std::array<char, 1024> error{};
  const int ok = mj_saveLastXML(tmpl.c_str(), m, error.data(), static_cast<int>(error.size()));
  std::string text = ok ? read_file(tmpl, "the saved MJCF") : std::string();
  std::filesystem::remove(tmpl);
  if (!ok) throw SceneError("team scene '" + scene + "': MuJoCo could not save the MJCF: " + error.data());
  return text;
}

std::vector<std::string> moving_joints(const std::string& urdf_text, const std::string& path) {
  TiXmlDocument doc;
  doc.Parse(urdf_text.c_str());
  std::vector<std::string> out;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  for (const TiXmlElement* j = robot ? robot->FirstChildElement("joint") : nullptr; j;
       j = j->NextSiblingElement("joint")) {
    const char* type = j->Attribute("type");
    if (type != nullptr && std::string(type) != "fixed") out.emplace_back(j->Attribute("name"));
  }
  if (out.empty()) throw SceneError(path + ": no moving joint");
  return out;
}

}  // namespace

std::string team_urdf(const TeamSceneSpec& spec) {
  TiXmlDocument out;
  TiXmlElement* team = out.InsertEndChild(TiXmlElement("robot"))->ToElement();
  team->SetAttribute("name", spec.name);
  TiXmlElement mj("mujoco");
  TiXmlElement compiler("compiler");
  compiler.SetAttribute("balanceinertia", "false");
  compiler.SetAttribute("fusestatic", "false");
  compiler.SetAttribute("discardvisual", "true");
  mj.InsertEndChild(compiler);
  team->InsertEndChild(mj);
  TiXmlElement root("link");
  root.SetAttribute("name", kRoot);
  team->InsertEndChild(root);
  std::set<std::string> names;
  for (const TeamMember& m : spec.members) {
    if (!names.insert(m.name).second)
      throw SceneError("team scene '" + spec.name + "': member '" + m.name + "' twice");
    const std::string text = read_file(m.urdf, "the URDF of team member '" + m.name + "'");
    TiXmlDocument doc;
    doc.Parse(text.c_str());
    if (doc.Error())
      throw SceneError(m.urdf + ":" + std::to_string(doc.ErrorRow()) + ": not XML: " + doc.ErrorDesc());
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    if (robot == nullptr) throw SceneError(m.urdf + ": no <robot> element");
    bool has_root = false, has_tool = false;
    for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
      const std::string name = l->Attribute("name") ? l->Attribute("name") : "";
      if (name == kRoot) {
        has_root = true;
        continue;
      }
      has_tool = has_tool || name == m.tool_link;
      TiXmlElement copy(*l);
      copy.SetAttribute("name", prefixed(m.name, name.c_str()));
      team->InsertEndChild(copy);
    }
    if (!has_root) throw SceneError(m.urdf + ": no root link '" + std::string(kRoot) + "' (the world frame)");
    if (!has_tool) throw SceneError(m.urdf + ": no link '" + m.tool_link + "'");
    for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      TiXmlElement copy(*j);
      copy.SetAttribute("name", prefixed(m.name, j->Attribute("name")));
      for (const char* tag : {"parent", "child"}) {
        TiXmlElement* e = copy.FirstChildElement(tag);
        if (e != nullptr && e->Attribute("link") != nullptr)
          e->SetAttribute("link", prefixed(m.name, e->Attribute("link")));
      }
      team->InsertEndChild(copy);
    }
  }
  TiXmlPrinter printer;
  printer.SetIndent("  ");
  out.Accept(&printer);
  return printer.Str();
}

TeamPlant::TeamPlant(const TeamSceneSpec& spec) : spec_(spec) {
  if (spec.members.empty()) throw SceneError("team scene '" + spec.name + "': no members");
  // URDF -> MJCF (MuJoCo's own import), then the welds, which URDF cannot say.
  const ModelPtr from_urdf = load_model_text(team_urdf(spec), spec.name + ".urdf", spec.name);
  std::string mjcf = last_xml_as_mjcf(from_urdf.get(), spec.name);
  std::string welds = "  <equality>\n";
  for (const TeamMember& m : spec.members) {
    welds += "    <weld name=\"grasp_" + m.name + "\" body1=\"" + prefixed(m.name, m.tool_link.c_str()) +
             "\" body2=\"" + kObject + "\" active=\"false\" solref=\"" + num(spec.weld_timeconst_s) + " " +
             num(spec.weld_dampratio) + "\"/>\n";
  }
  welds += "  </equality>\n";
  // The object: a free rigid body at the top level of the world (MuJoCo
  // allows a free joint only there, and URDF allows one tree only).
  const TeamObject& o = spec.object;
  const Eigen::Matrix3d& J = o.inertia_com_kg_m2;
  const std::string object = "    <body name=\"" + std::string(kObject) + "\">\n      <freejoint/>\n" +
                             "      <inertial pos=\"" + num(o.com_m.x()) + " " + num(o.com_m.y()) + " " +
                             num(o.com_m.z()) + "\" mass=\"" + num(o.mass_kg) + "\" fullinertia=\"" +
                             num(J(0, 0)) + " " + num(J(1, 1)) + " " + num(J(2, 2)) + " " + num(J(0, 1)) +
                             " " + num(J(0, 2)) + " " + num(J(1, 2)) + "\"/>\n    </body>\n";
  const std::size_t world_end = mjcf.rfind("</worldbody>");
  if (world_end == std::string::npos)
    throw SceneError("team scene '" + spec.name + "': unexpected MJCF from MuJoCo (no worldbody)");
  mjcf.insert(world_end, object);
  const std::size_t end = mjcf.rfind("</mujoco>");
  if (end == std::string::npos)
    throw SceneError("team scene '" + spec.name + "': unexpected MJCF from MuJoCo");
  mjcf.insert(end, welds);
  model_ = load_model_text(mjcf, spec.name + ".xml", spec.name);
  mjModel* m = model_.get();
  m->opt.timestep = spec.timestep_s;
  m->opt.gravity[0] = 0.0;
  m->opt.gravity[1] = 0.0;
  m->opt.gravity[2] = -spec.gravity_m_s2;
  m->opt.tolerance = spec.solver_tolerance;
  m->opt.iterations = spec.solver_iterations;
  if (spec.weld_impedance > 0.0) {
    for (int e = 0; e < m->neq; ++e) {
      m->eq_solimp[mjNIMP * e] = spec.weld_impedance;
      m->eq_solimp[mjNIMP * e + 1] = spec.weld_impedance;
    }
  }
  // Vehicles and the object do not touch each other or the floor: the
  // grasps are the welds, and nothing else is in contact.
  for (int g = 0; g < m->ngeom; ++g) {
    m->geom_contype[g] = 0;
    m->geom_conaffinity[g] = 0;
  }
  const auto body = [&](const std::string& name) {
    const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (id < 0) throw SceneError("team scene '" + spec.name + "': no body '" + name + "'");
    return id;
  };
  for (const TeamMember& tm : spec.members) {
    Member mem;
    for (const std::string& j : moving_joints(read_file(tm.urdf, "a URDF"), tm.urdf)) {
      const int id = mj_name2id(m, mjOBJ_JOINT, prefixed(tm.name, j.c_str()).c_str());
      if (id < 0)
        throw SceneError("team scene '" + spec.name + "': joint '" + j + "' of '" + tm.name + "' lost");
      mem.qpos.push_back(m->jnt_qposadr[id]);
      mem.dof.push_back(m->jnt_dofadr[id]);
    }
    if (!tm.armature.empty()) {
      if (tm.armature.size() != mem.dof.size())
        throw SceneError("team scene '" + spec.name + "': member '" + tm.name + "' armature has " +
                         std::to_string(tm.armature.size()) + " entries for " +
                         std::to_string(mem.dof.size()) + " joints");
      for (std::size_t i = 0; i < mem.dof.size(); ++i) m->dof_armature[mem.dof[i]] = tm.armature[i];
    }
    mem.tool_body = body(prefixed(tm.name, tm.tool_link.c_str()));
    mem.sensor_body = body(prefixed(tm.name, tm.sensor_link.c_str()));
    mem.weld = mj_name2id(m, mjOBJ_EQUALITY, ("grasp_" + tm.name).c_str());
    members_.push_back(mem);
  }
  object_body_ = body(kObject);
  const int free = m->body_jntadr[object_body_];
  object_qpos_ = m->jnt_qposadr[free];
  object_dof_ = m->jnt_dofadr[free];
  data_ = make_data(m);
  efc_masked_.assign(static_cast<std::size_t>(m->njmax), 0.0);
  qfrc_.assign(static_cast<std::size_t>(m->nv), 0.0);
  mj_forward(m, data_.get());
}

void TeamPlant::set_state(int k, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const Member& mem = members_[idx(k)];
  if (q.size() != static_cast<Eigen::Index>(mem.qpos.size()) || qd.size() != q.size())
    throw SceneError("TeamPlant::set_state: member " + std::to_string(k) + " has " +
                     std::to_string(mem.qpos.size()) + " joints");
  for (std::size_t i = 0; i < mem.qpos.size(); ++i) {
    data_->qpos[mem.qpos[i]] = q(static_cast<Eigen::Index>(i));
    data_->qvel[mem.dof[i]] = qd(static_cast<Eigen::Index>(i));
  }
  mj_forward(model_.get(), data_.get());
}

void TeamPlant::set_object_pose(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  double* p = data_->qpos + object_qpos_;
  p[0] = T.translation().x();
  p[1] = T.translation().y();
  p[2] = T.translation().z();
  p[3] = q.w();
  p[4] = q.x();
  p[5] = q.y();
  p[6] = q.z();
  for (int i = 0; i < 6; ++i) data_->qvel[object_dof_ + i] = 0.0;
  mj_forward(model_.get(), data_.get());
}

void TeamPlant::set_object_twist(const Vec6& twist) {
  // Free joint: linear velocity of the body origin (world), angular velocity in the body frame.
  const Eigen::Vector3d w_local = T_world_object().linear().transpose() * twist.head<3>();
  double* v = data_->qvel + object_dof_;
  for (int i = 0; i < 3; ++i) {
    v[i] = twist(3 + i);
    v[3 + i] = w_local(i);
  }
  mj_forward(model_.get(), data_.get());
}

void TeamPlant::grasp() {
  mjModel* m = model_.get();
  const Eigen::Isometry3d T_wo = T_world_object();
  for (const Member& mem : members_) {
    // relpose: the object (body2) in the tool's frame (body1).
    const Eigen::Isometry3d T_to = body_pose(data_.get(), mem.tool_body).inverse() * T_wo;
    const Eigen::Quaterniond q(T_to.linear());
    double* e = m->eq_data + mjNEQDATA * mem.weld;
    e[0] = e[1] = e[2] = 0.0;  // anchor
    e[3] = T_to.translation().x();
    e[4] = T_to.translation().y();
    e[5] = T_to.translation().z();
    e[6] = q.w();
    e[7] = q.x();
    e[8] = q.y();
    e[9] = q.z();
    e[10] = 1.0;  // torquescale
    m->eq_active[mem.weld] = 1;
  }
  grasped_ = true;
  mj_forward(m, data_.get());
}

void TeamPlant::set_torque(int k, const Eigen::Ref<const Eigen::VectorXd>& tau) {
  const Member& mem = members_[idx(k)];
  for (std::size_t i = 0; i < mem.dof.size(); ++i)
    data_->qfrc_applied[mem.dof[i]] = tau(static_cast<Eigen::Index>(i));
}

void TeamPlant::step(double dt_s) {
  const int substeps = std::max(1, static_cast<int>(std::lround(dt_s / model_->opt.timestep)));
  for (int s = 0; s < substeps; ++s) mj_step(model_.get(), data_.get());
}

Eigen::VectorXd TeamPlant::q(int k) const {
  const Member& mem = members_[idx(k)];
  Eigen::VectorXd out(static_cast<Eigen::Index>(mem.qpos.size()));
  for (std::size_t i = 0; i < mem.qpos.size(); ++i)
    out(static_cast<Eigen::Index>(i)) = data_->qpos[mem.qpos[i]];
  return out;
}

Eigen::VectorXd TeamPlant::qd(int k) const {
  const Member& mem = members_[idx(k)];
  Eigen::VectorXd out(static_cast<Eigen::Index>(mem.dof.size()));
  for (std::size_t i = 0; i < mem.dof.size(); ++i)
    out(static_cast<Eigen::Index>(i)) = data_->qvel[mem.dof[i]];
  return out;
}

double TeamPlant::joint_inertia(int k, int j) const noexcept {
  return data_->qM[model_->dof_Madr[members_[idx(k)].dof[static_cast<std::size_t>(j)]]];
}

double TeamPlant::time_s() const noexcept {
  return data_->time;
}

Eigen::Isometry3d TeamPlant::T_world_tool(int k) const {
  return body_pose(data_.get(), members_[idx(k)].tool_body);
}
Eigen::Isometry3d TeamPlant::T_world_sensor(int k) const {
  return body_pose(data_.get(), members_[idx(k)].sensor_body);
}
Eigen::Isometry3d TeamPlant::T_world_object() const {
  return body_pose(data_.get(), object_body_);
}

TeamPlant::Vec6 TeamPlant::object_twist() const {
  // Free joint: linear velocity of the body origin (world), angular velocity in the body frame.
  const double* v = data_->qvel + object_dof_;
  const Eigen::Matrix3d R = T_world_object().linear();
  Vec6 t;
  t.head<3>() = R * Eigen::Vector3d(v[3], v[4], v[5]);
  t.tail<3>() << v[0], v[1], v[2];
  return t;
}

TeamPlant::Vec6 TeamPlant::object_acceleration() {
  mj_forward(model_.get(), data_.get());
  const double* a = data_->qacc + object_dof_;
  // d/dt (R ω_local) = R ω̇_local: the ω × ω term vanishes.
  Vec6 out;
  out.head<3>() = T_world_object().linear() * Eigen::Vector3d(a[3], a[4], a[5]);
  out.tail<3>() << a[0], a[1], a[2];
  return out;
}

TeamPlant::Vec6 TeamPlant::weld_wrench_at_object(int k) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_forward(m, d);
  const int weld = members_[idx(k)].weld;
  for (int r = 0; r < d->nefc; ++r)
    efc_masked_[static_cast<std::size_t>(r)] =
        d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == weld ? d->efc_force[r] : 0.0;
  mj_mulJacTVec(m, d, qfrc_.data(), efc_masked_.data());
  // The free joint's generalized force: the world force at the body origin,
  // then the torque about it in the body frame.
  const double* f = qfrc_.data() + object_dof_;
  Vec6 w;
  w.head<3>() = T_world_object().linear() * Eigen::Vector3d(f[3], f[4], f[5]);
  w.tail<3>() << f[0], f[1], f[2];
  return w;
}

TeamPlant::Vec6 TeamPlant::grasp_wrench_world(int k) {
  Vec6 w = weld_wrench_at_object(k);
  const Eigen::Vector3d r = T_world_object().translation() - T_world_tool(k).translation();
  w.head<3>() += r.cross(Eigen::Vector3d(w.tail<3>()));  // moment about the tool point
  return w;
}

TeamPlant::Vec6 TeamPlant::sensor_wrench(int k) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const Vec6 w_obj = weld_wrench_at_object(k);  // exact (efc rows through the Jacobian); runs mj_forward
  mj_rnePostConstraint(m, d);
  const Member& mem = members_[idx(k)];
  // cfrc_int: force of the parent on the body's subtree, [torque; force],
  // world orientation, about subtree_com of the tree's root body; it is the
  // subtree's inertial and gravity load minus its cfrc_ext.
  const double* f = d->cfrc_int + 6 * mem.sensor_body;
  const int root = m->body_rootid[mem.sensor_body];
  const Eigen::Vector3d c(d->subtree_com[3 * root], d->subtree_com[3 * root + 1],
                          d->subtree_com[3 * root + 2]);
  Eigen::Vector3d n_c(f[0], f[1], f[2]);
  Eigen::Vector3d force(f[3], f[4], f[5]);
  // MuJoCo 2.2's post-constraint pass puts the weld into the tool's
  // cfrc_ext with the right force but not the right torque (its rotational
  // rows enter as a world torque, while the weld's rotational Jacobian is
  // ½ R_objᵀ(Jω₁ − Jω₂)). Take MuJoCo's weld term out and put the exact one
  // in: the weld pushes the tool with −w_obj at the object's origin.
  const double* e = d->cfrc_ext + 6 * mem.tool_body;
  const Eigen::Vector3d f_obj = w_obj.tail<3>();
  const Eigen::Vector3d p_o = T_world_object().translation();
  const Eigen::Vector3d n_tool_c = -(Eigen::Vector3d(w_obj.head<3>()) + (p_o - c).cross(f_obj));
  n_c += Eigen::Vector3d(e[0], e[1], e[2]) - n_tool_c;
  force += Eigen::Vector3d(e[3], e[4], e[5]) + f_obj;
  const Eigen::Isometry3d T_ws = T_world_sensor(k);
  const Eigen::Vector3d n_s = n_c + (c - T_ws.translation()).cross(force);
  Vec6 w;
  w.head<3>() = T_ws.linear().transpose() * n_s;
  w.tail<3>() = T_ws.linear().transpose() * force;
  return w;
}

}  // namespace tandem::sim
