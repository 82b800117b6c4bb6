#include "vehicle/vehicle_config.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "vehicle/robot_type.hpp"

namespace tandem::vehicle {
namespace {

using schema::Values;

/// Top-level keys that are sections, checked here or by another loader.
constexpr std::string_view kSections[] = {"rt", "robot", "limits", "gains", "lcm", "buses", "nodes"};
/// Sections parsed elsewhere (vehicle/vehicle_can.*): accepted, not checked here.
constexpr std::string_view kForeignSections[] = {"buses", "nodes"};

template <std::size_t N>
std::array<double, N> to_array(const std::vector<double>& v) {
  std::array<double, N> a{};
  std::copy_n(v.begin(), std::min(N, v.size()), a.begin());
  return a;
}

/// The arrays with one entry per joint: their common length is the joint count.
struct PerJoint {
  std::string_view section;
  std::string_view key;
};
constexpr PerJoint kPerJoint[] = {{"robot", "armature_kg_m2"}, {"robot", "q_nominal"}, {"limits", "q_min"},
                                  {"limits", "q_max"},         {"limits", "dq_max"},   {"limits", "tau_max"}};

const schema::FieldSpec& spec_of(const PerJoint& a) {
  for (const schema::FieldSpec& f : a.section == "robot" ? vehicle_schema::robot() : vehicle_schema::limits())
    if (f.key == a.key) return f;
  throw std::logic_error("vehicle schema: no field " + std::string(a.key));
}

/// The joint count: the length most per-joint arrays agree on (a tie goes
/// to the first of kPerJoint), so that one wrong array is the one named.
/// Arrays that had an issue of their own do not vote; an empty array is an
/// issue here. Returns 0 if there is no usable count (issues added).
std::size_t check_joint_count(const Values& v, const toml::table& root, const schema::Context& ctx) {
  const auto name_of = [](const PerJoint& a) { return std::string(a.section) + "." + std::string(a.key); };
  std::map<std::size_t, int> votes;
  for (const PerJoint& a : kPerJoint) {
    const std::size_t len = v.reals(name_of(a)).size();
    if (len != 0) ++votes[len];
  }
  std::size_t n = 0;
  int best = 0;
  for (const PerJoint& a : kPerJoint) {
    const std::size_t len = v.reals(name_of(a)).size();
    if (len != 0 && votes[len] > best) {
      best = votes[len];
      n = len;
    }
  }
  const std::string range = std::to_string(kMinJoints) + ".." + std::to_string(kMaxJoints) +
                            " joints: x_b, y_b, theta_b and 1.." + std::to_string(kMaxJoints - kBaseJoints) +
                            " arm joints";
  if (n != 0 && (n < kMinJoints || n > kMaxJoints)) {
    for (const PerJoint& a : kPerJoint) {
      const std::string name = name_of(a);
      if (v.reals(name).size() == n) {
        ctx.issues->add(
            v.file(name), v.line(name), name,
            std::to_string(n) + " entries: the vehicle would have " + std::to_string(n) + " joints", range);
      }
    }
    return 0;
  }
  for (const PerJoint& a : kPerJoint) {
    const std::string name = name_of(a);
    const std::size_t len = v.reals(name).size();
    const toml::array* given = root.at_path(name).as_array();
    const bool empty = len == 0 && given != nullptr && given->empty();  // not one that had an issue
    if (empty && n == 0) {
      ctx.issues->add(v.file(name), v.line(name), name, "empty", "one entry per joint, " + range);
    } else if ((len != 0 || empty) && len != n) {
      schema::FieldSpec f = spec_of(a);
      f.length = n;
      ctx.issues->add(v.file(name), v.line(name), name, "wrong length: " + std::to_string(len) + " elements",
                      schema::allowed_text(f) + ", one per joint like the other per-joint arrays");
    }
  }
  return n;
}

void check_cross_fields(const Values& v, const schema::Context& ctx, const std::string& urdf_resolved) {
  const std::string& name = v.text("name");
  if (!valid_vehicle_name(name) && v.line("name") != 0) {
    ctx.issues->add(v.file("name"), v.line("name"), "name", "invalid name: \"" + name + "\"",
                    "[a-z0-9_]+, not empty");
  }
  const auto& lo = v.reals("limits.q_min");
  const auto& hi = v.reals("limits.q_max");
  if (lo.size() == hi.size()) {
    for (std::size_t i = 0; i < lo.size(); ++i) {
      if (!(lo[i] < hi[i])) {
        ctx.issues->add(v.file("limits.q_max"), v.line("limits.q_max"),
                        "limits.q_max[" + std::to_string(i) + "]",
                        "not above limits.q_min[" + std::to_string(i) + "]", "q_max > q_min");
      }
    }
  }
  if (v.line("robot.urdf") != 0 && !std::filesystem::is_regular_file(urdf_resolved)) {
    ctx.issues->add(v.file("robot.urdf"), v.line("robot.urdf"), "robot.urdf",
                    "file not found: " + urdf_resolved,
                    "an existing URDF, relative to the file that sets it");
  }
}

}  // namespace

VehicleConfig load_vehicle(const std::string& path) {
  schema::ConfigIssues issues;
  const schema::Context ctx{path, &issues};
  std::shared_ptr<const toml::table> doc = load_vehicle_document(ctx);
  if (doc == nullptr) issues.throw_if_any();

  Values v;
  const toml::table& root = *doc;
  schema::check_table(&root, "", vehicle_schema::top(), ctx, v, kSections);
  schema::check_table(schema::section(root, "rt", "rt", ctx), "rt", vehicle_schema::rt(), ctx, v);
  schema::check_table(schema::section(root, "robot", "robot", ctx), "robot", vehicle_schema::robot(), ctx, v);
  schema::check_table(schema::section(root, "limits", "limits", ctx), "limits", vehicle_schema::limits(), ctx,
                      v);
  schema::check_table(schema::section(root, "gains", "gains", ctx), "gains", vehicle_schema::gains(), ctx, v);
  schema::check_table(schema::section(root, "lcm", "lcm", ctx), "lcm", vehicle_schema::lcm(), ctx, v);
  for (const std::string_view s : kForeignSections)
    (void)schema::section(root, s, std::string(s), ctx);  // must be tables

  // Relative to the file that wrote it: a robot type names its URDF from its own folder.
  const std::filesystem::path dir = std::filesystem::path(v.file("robot.urdf")).parent_path();
  const std::string urdf = (dir / v.text("robot.urdf")).lexically_normal().string();
  check_cross_fields(v, ctx, urdf);
  const std::size_t n_joints = check_joint_count(v, root, ctx);
  issues.throw_if_any();

  VehicleConfig c;
  c.file = path;
  c.name = v.text("name");
  c.n_joints = n_joints;
  c.rt.core = static_cast<int>(v.integer("rt.core"));
  c.rt.priority = static_cast<int>(v.integer("rt.priority"));
  c.rt.period_ns = v.integer("rt.period_us") * 1000;
  c.rt.overrun_limit = static_cast<int>(v.integer("rt.overrun_limit"));
  c.rt.feedback_timeout_ms = static_cast<int>(v.integer("rt.feedback_timeout_ms"));
  c.rt.rights = v.text("rt.rights") == "enforce" ? RightsPolicy::kEnforce : RightsPolicy::kBestEffort;
  c.rt.cpu_dma_latency_us = static_cast<int>(v.integer("rt.cpu_dma_latency_us"));

  c.robot.urdf_path = urdf;
  c.robot.operational_frame = v.text("robot.operational_frame");
  c.robot.armature_kg_m2 = v.reals("robot.armature_kg_m2");
  c.robot.effective_mass_cap_kg = v.real("robot.effective_mass_cap_kg");
  c.robot.char_length_m = v.real("robot.char_length_m");
  c.robot.q_nominal = v.reals("robot.q_nominal");
  c.robot.sensor_frame = v.text("robot.sensor_frame");
  c.robot.wrist_frame = v.text("robot.wrist_frame");
  c.robot.tool_mass_kg = v.real("robot.tool_mass_kg");
  c.robot.tool_com_sensor_m = to_array<3>(v.reals("robot.tool_com_sensor_m"));

  c.limits.q_min = v.reals("limits.q_min");
  c.limits.q_max = v.reals("limits.q_max");
  c.limits.dq_max = v.reals("limits.dq_max");
  c.limits.tau_max = v.reals("limits.tau_max");
  c.limits.fstar_linear_max_m_s2 = v.real("limits.fstar_linear_max_m_s2");
  c.limits.fstar_angular_max_rad_s2 = v.real("limits.fstar_angular_max_rad_s2");
  c.limits.safe_state = v.text("limits.safe_state") == "joint_damping" ? SafeState::kJointDamping
                                                                       : SafeState::kZeroTorqueBrakes;
  c.limits.safe_damping_Nms_rad = v.real("limits.safe_damping_Nms_rad");
  c.limits.posture_band_rad = v.real("limits.posture_band_rad");

  for (std::size_t i = 0; i < gains::kNumGains; ++i) {
    c.gains[i] = v.real("gains." + std::string(gains::kGainFields[i].name));
  }

  c.lcm.url = v.text("lcm.url");
  c.lcm.telemetry_decimation = static_cast<int>(v.integer("lcm.telemetry_decimation"));
  c.doc = std::move(doc);
  return c;
}

bool valid_vehicle_name(std::string_view name) noexcept {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

void set_instance_name(VehicleConfig& vehicle, const std::string& name) {
  if (!valid_vehicle_name(name))
    throw schema::ConfigError("--name: invalid vehicle name \"" + name +
                              "\" (allowed: [a-z0-9_]+, not empty)");
  vehicle.name = name;
}

}  // namespace tandem::vehicle
