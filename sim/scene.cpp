#include "sim/scene.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "sim/mujoco_model.hpp"

namespace tandem::sim {
namespace {

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(17) << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

}  // namespace

std::string scene_urdf(const SceneSpec& spec) {
  std::ifstream in(spec.robot_urdf);
  if (!in) throw SceneError(spec.robot_urdf + ": cannot read the robot URDF of scene '" + spec.name + "'");
  std::stringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  const auto end = text.rfind("</robot>");
  if (end == std::string::npos) throw SceneError(spec.robot_urdf + ": no </robot> element");
  const auto root_pos = text.find("<link name=\"");
  if (root_pos == std::string::npos) throw SceneError(spec.robot_urdf + ": no <link>");
  const auto name_start = root_pos + 12;
  const std::string root = text.substr(name_start, text.find('"', name_start) - name_start);

  std::ostringstream add;
  add << std::setprecision(17);
  add << "  <!-- scene '" << spec.name << "' (tandem-sim): tool tip and fixed surfaces -->\n";
  add << "  <link name=\"tandem_tool_tip\"><collision><origin xyz=\"0 0 0\"/><geometry><sphere radius=\""
      << spec.tool_tip_radius_m << "\"/></geometry></collision></link>\n";
  add << "  <joint name=\"tandem_tool_tip_joint\" type=\"fixed\"><parent link=\"" << spec.tool_link
      << "\"/><child link=\"tandem_tool_tip\"/><origin xyz=\"0 0 0\"/></joint>\n";
  for (const Surface& s : spec.surfaces) {
    add << "  <link name=\"surface_" << s.name
        << "\"><collision><origin xyz=\"0 0 0\"/><geometry><box size=\"" << vec(2.0 * s.half_size_m)
        << "\"/></geometry></collision></link>\n";
    add << "  <joint name=\"surface_" << s.name << "_joint\" type=\"fixed\"><parent link=\"" << root
        << "\"/><child link=\"surface_" << s.name << "\"/><origin xyz=\"" << vec(s.p_world_m) << "\" rpy=\""
        << vec(s.rpy_rad) << "\"/></joint>\n";
  }
  text.insert(end, add.str());
  return text;
}

}  // namespace tandem::sim
