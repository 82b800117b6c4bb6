#include "sim/scene.hpp"

#include <tinyxml.h>

#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <string>

#include "sim/mujoco_model.hpp"

namespace tandem::sim {
namespace {

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(17) << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

/// <tag name="name"/> appended to `parent`; returns it.
TiXmlElement* add(TiXmlNode& parent, const char* tag, const std::string& name = {}) {
  TiXmlElement e(tag);
  if (!name.empty()) e.SetAttribute("name", name);
  return parent.InsertEndChild(e)->ToElement();
}

void add_collision_link(TiXmlElement& robot, const std::string& name, const char* shape, const char* attr,
                        const std::string& value) {
  TiXmlElement* link = add(robot, "link", name);
  TiXmlElement* col = add(*link, "collision");
  add(*col, "origin")->SetAttribute("xyz", "0 0 0");
  add(*add(*col, "geometry"), shape)->SetAttribute(attr, value);
}

void add_fixed_joint(TiXmlElement& robot, const std::string& name, const std::string& parent,
                     const std::string& child, const std::string& xyz, const std::string& rpy) {
  TiXmlElement* j = add(robot, "joint", name);
  j->SetAttribute("type", "fixed");
  add(*j, "parent")->SetAttribute("link", parent);
  add(*j, "child")->SetAttribute("link", child);
  TiXmlElement* o = add(*j, "origin");
  o->SetAttribute("xyz", xyz);
  if (!rpy.empty()) o->SetAttribute("rpy", rpy);
}

}  // namespace

std::string scene_urdf(const SceneSpec& spec) {
  std::ifstream in(spec.robot_urdf);
  if (!in) throw SceneError(spec.robot_urdf + ": cannot read the robot URDF of scene '" + spec.name + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  // Parsed, not searched as text (issue 14): the root link is the link no
  // joint has as its child, wherever it stands in the file and whatever
  // the comments say.
  TiXmlDocument doc;
  doc.Parse(buf.str().c_str());
  if (doc.Error())
    throw SceneError(spec.robot_urdf + ":" + std::to_string(doc.ErrorRow()) +
                     ": not XML: " + doc.ErrorDesc());
  TiXmlElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw SceneError(spec.robot_urdf + ": no <robot> element");
  std::set<std::string> children;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* c = j->FirstChildElement("child");
    if (c != nullptr && c->Attribute("link") != nullptr) children.insert(c->Attribute("link"));
  }
  std::string root;
  bool tool_found = false;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr) continue;
    if (root.empty() && children.count(name) == 0) root = name;
    tool_found = tool_found || spec.tool_link == name;
  }
  if (root.empty()) throw SceneError(spec.robot_urdf + ": no root <link> (every link is a joint's child)");
  if (!tool_found)
    throw SceneError(spec.robot_urdf + ": scene '" + spec.name + "': no link '" + spec.tool_link + "'");

  robot->InsertEndChild(
      TiXmlComment((" scene '" + spec.name + "' (tandem-sim): tool tip and fixed surfaces ").c_str()));
  add_collision_link(*robot, "tandem_tool_tip", "sphere", "radius", num(spec.tool_tip_radius_m));
  add_fixed_joint(*robot, "tandem_tool_tip_joint", spec.tool_link, "tandem_tool_tip", "0 0 0", "");
  for (const Surface& s : spec.surfaces) {
    add_collision_link(*robot, "surface_" + s.name, "box", "size", vec(2.0 * s.half_size_m));
    add_fixed_joint(*robot, "surface_" + s.name + "_joint", root, "surface_" + s.name, vec(s.p_world_m),
                    vec(s.rpy_rad));
  }
  TiXmlPrinter printer;
  printer.SetIndent("  ");
  doc.Accept(&printer);
  return printer.Str();
}

}  // namespace tandem::sim
