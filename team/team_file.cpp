#include "team/team_file.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "control/rotation.hpp"
#include "cooperation/cooperation_error.hpp"
#include "schema/schema.hpp"

namespace tandem::team {
namespace {

using schema::FieldSpec;
using schema::Type;
using schema::Values;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kZero3[] = {0, 0, 0};
constexpr int kMaxSegments = 32;  // control::Trajectory holds 128 moves and holds

const std::vector<FieldSpec> kTop{
    {.key = "name", .type = Type::kString, .description = "team task name (out/demo-<name>/)"},
    {.key = "description", .type = Type::kString, .def = std::string_view(""), .description = "one line"},
    {.key = "start_delay_s",
     .type = Type::kFloat,
     .unit = "s",
     .def = 3.0,
     .min = 0.5,
     .max = 60,
     .description = "from the moment every vehicle accepted the task to the common start"},
    {.key = "hold_start_s",
     .type = Type::kFloat,
     .unit = "s",
     .def = 1.0,
     .min = 0,
     .max = 60,
     .description = "at rest at the start pose before the first segment"},
    {.key = "final_hold_s",
     .type = Type::kFloat,
     .unit = "s",
     .def = 1.0,
     .min = 0,
     .max = 60,
     .description = "at rest after the last segment"},
    {.key = "max_condition",
     .type = Type::kFloat,
     .def = 1e8,
     .min = 10,
     .max = 1e8,  // THEORY.md 7.4: cond(G) < 1e8
     .description = "the grasp geometry is refused when cond(G) (2-norm) is at or above this"},
};

const std::vector<FieldSpec> kObject{
    {.key = "mass_kg", .type = Type::kFloat, .unit = "kg", .min = 0.01, .max = 500, .description = "m_L"},
    {.key = "com_m",
     .type = Type::kFloats,
     .unit = "m",
     .def = std::span<const double>(kZero3),
     .min = -5,
     .max = 5,
     .description = "centre of mass c in the object frame O",
     .length = 3},
    {.key = "inertia_kg_m2",
     .type = Type::kFloats,
     .unit = "kg m^2",
     .min = 1e-6,
     .max = 1000,
     .description = "I_xx, I_yy, I_zz about the COM, object-frame axes",
     .length = 3},
    {.key = "inertia_products_kg_m2",
     .type = Type::kFloats,
     .unit = "kg m^2",
     .def = std::span<const double>(kZero3),
     .min = -1000,
     .max = 1000,
     .description = "I_xy, I_xz, I_yz about the COM",
     .length = 3},
};

const std::vector<FieldSpec> kGrasp{
    {.key = "vehicle",
     .type = Type::kString,
     .description = "the vehicle holding this grasp (its vehicle file's name)"},
    {.key = "point_m",
     .type = Type::kFloats,
     .unit = "m",
     .min = -5,
     .max = 5,
     .description = "grasp point r_i in the object frame O (the vehicle's operational point)",
     .length = 3},
    {.key = "rpy_deg",
     .type = Type::kFloats,
     .unit = "deg",
     .def = std::span<const double>(kZero3),
     .min = -360,
     .max = 360,
     .description = "orientation of the vehicle's operational frame in O (URDF roll-pitch-yaw)",
     .length = 3},
};

const std::vector<FieldSpec> kGains{
    {.key = "kp_lin_1_s2",
     .type = Type::kFloat,
     .unit = "1/s^2",
     .def = 400.0,
     .min = 0,
     .max = 2500,
     .description = "object position stiffness per unit mass"},
    {.key = "kv_lin_1_s",
     .type = Type::kFloat,
     .unit = "1/s",
     .def = 40.0,
     .min = 0,
     .max = 200,
     .description = "object position damping per unit mass"},
    {.key = "kp_ang_1_s2",
     .type = Type::kFloat,
     .unit = "1/s^2",
     .def = 400.0,
     .min = 0,
     .max = 2500,
     .description = "object orientation stiffness"},
    {.key = "kv_ang_1_s",
     .type = Type::kFloat,
     .unit = "1/s",
     .def = 40.0,
     .min = 0,
     .max = 200,
     .description = "object orientation damping"},
    {.key = "kf",
     .type = Type::kFloat,
     .def = 0.1,
     .min = 0,
     .max = 1,
     .description = "grasp force gain K_f (THEORY.md 7.6: < 0.21 for K_v = 40 1/s and a 30 Hz filter)"},
    {.key = "max_lin_accel_m_s2",
     .type = Type::kFloat,
     .unit = "m/s^2",
     .def = 10.0,
     .min = 0.1,
     .max = 100,
     .description = "saturation of |f*| (linear)"},
    {.key = "max_ang_accel_rad_s2",
     .type = Type::kFloat,
     .unit = "rad/s^2",
     .def = 20.0,
     .min = 0.1,
     .max = 200,
     .description = "saturation of |f*| (angular)"},
};

const std::vector<FieldSpec> kSegment{
    {.key = "dp_m",
     .type = Type::kFloats,
     .unit = "m",
     .def = std::span<const double>(kZero3),
     .min = -20,
     .max = 20,
     .description = "move of O, world-aligned, from where the previous segment ended",
     .length = 3},
    {.key = "dyaw_deg",
     .type = Type::kFloat,
     .unit = "deg",
     .def = 0.0,
     .min = -180,
     .max = 180,
     .description = "turn of the object about the world vertical through O"},
    {.key = "duration_s",
     .type = Type::kFloat,
     .unit = "s",
     .min = 0.2,
     .max = 120,
     .description = "minimum-jerk move, at rest at both ends"},
    {.key = "hold_s",
     .type = Type::kFloat,
     .unit = "s",
     .def = 0.0,
     .min = 0,
     .max = 60,
     .description = "at rest after the move"},
};

constexpr std::string_view kTopSections[] = {"object", "grasps", "gains", "internal", "segments"};

Eigen::Vector3d vec3(const std::vector<double>& v) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < std::min<std::size_t>(3, v.size()); ++i) x(static_cast<Eigen::Index>(i)) = v[i];
  return x;
}

std::string names_of(const cooperation::VirtualLinkage& l) {
  std::string s;
  for (int k = 0; k < l.internal_size(); ++k) {
    if (k > 0) s += ", ";
    s += std::string(l.internal_name(k));
  }
  return s;
}

std::string joined(std::span<const std::string> names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

int TeamFile::grasp_of(const std::string& vehicle) const noexcept {
  for (std::size_t i = 0; i < grasps.size(); ++i)
    if (grasps[i].vehicle == vehicle) return static_cast<int>(i);
  return -1;
}

namespace {
TeamFile load_team_from(const std::string& path, const std::string_view* text,
                        std::span<const std::string> known_vehicles) {
  schema::ConfigIssues issues;
  const schema::Context ctx{path, &issues};
  std::shared_ptr<const toml::table> doc =
      text != nullptr ? schema::parse_text(ctx, *text) : schema::parse_file(ctx);
  issues.throw_if_any();
  const toml::table& root = *doc;

  Values v;
  schema::check_table(&root, "", kTop, ctx, v, kTopSections);
  const toml::table* object = schema::section(root, "object", "object", ctx);
  schema::check_table(object, "object", kObject, ctx, v);
  schema::check_table(schema::section(root, "gains", "gains", ctx), "gains", kGains, ctx, v);
  const std::vector<Values> grasps = schema::check_array(root, "grasps", "grasps", kGrasp, ctx);
  const std::vector<Values> segments = schema::check_array(root, "segments", "segments", kSegment, ctx);
  const toml::table* internal = schema::section(root, "internal", "internal", ctx);

  TeamFile t;
  t.file = path;
  const toml::node* grasps_node = root.get("grasps");
  const std::size_t grasps_line = grasps_node != nullptr ? schema::line_of(*grasps_node) : 0;
  if (grasps.size() < 2 || grasps.size() > static_cast<std::size_t>(cooperation::kMaxGrasps)) {
    issues.add(path, grasps_line, "grasps", "has " + std::to_string(grasps.size()) + " grasps",
               "2 or 3 [[grasps]] (the virtual linkage of THEORY.md 7.4)");
  }
  // An element that is not a table was reported and left out: the indices
  // of the rest no longer name their keys, so the grasps wait for a fix.
  const toml::array* grasps_array = grasps_node != nullptr ? grasps_node->as_array() : nullptr;
  const bool grasps_whole = grasps_array == nullptr || grasps_array->size() == grasps.size();
  std::set<std::string> seen;
  for (std::size_t i = 0; grasps_whole && i < grasps.size(); ++i) {
    const std::string k = "grasps[" + std::to_string(i) + "]";
    TeamGrasp g;
    g.vehicle = grasps[i].text(k + ".vehicle");
    g.frame.r_O_m = vec3(grasps[i].reals(k + ".point_m"));
    g.frame.R_O_G = control::rotation_from_rpy(vec3(grasps[i].reals(k + ".rpy_deg")) * kDeg);
    const std::size_t line = grasps[i].line(k + ".vehicle");
    if (!seen.insert(g.vehicle).second) {
      issues.add(path, line, k + ".vehicle", "vehicle \"" + g.vehicle + "\" holds two grasps",
                 "one grasp per vehicle");
    }
    if (!known_vehicles.empty() &&
        std::find(known_vehicles.begin(), known_vehicles.end(), g.vehicle) == known_vehicles.end()) {
      issues.add(path, line, k + ".vehicle", "unknown vehicle \"" + g.vehicle + "\"", joined(known_vehicles));
    }
    t.grasps.push_back(g);
  }
  if (segments.empty() || segments.size() > static_cast<std::size_t>(kMaxSegments)) {
    const toml::node* n = root.get("segments");
    issues.add(path, n != nullptr ? schema::line_of(*n) : 0, "segments",
               "has " + std::to_string(segments.size()) + " segments", "1.." + std::to_string(kMaxSegments));
  }
  // THEORY.md 7.6: a rigid grasp is damped by the object's K_v only, and the
  // sensed wrench is filtered at 30 Hz (the vehicles' force_filter_Hz
  // default): K_f < K_v / (2π · 30 Hz).
  const double kf_max =
      std::min(v.real("gains.kv_lin_1_s"), v.real("gains.kv_ang_1_s")) / (2.0 * std::numbers::pi * 30.0);
  if (v.real("gains.kf") >= kf_max) {
    issues.add(path, v.line("gains.kf"), "gains.kf",
               "K_f = " + std::to_string(v.real("gains.kf")) + " is not below K_v / (2 pi 30 Hz) = " +
                   std::to_string(kf_max) + " (THEORY.md 7.6: the grasp force loop on a rigid grasp)",
               "0 <= kf < min(kv_lin_1_s, kv_ang_1_s) / 188.5");
  }
  // The geometry and the object, as the laws will use them (once every
  // field is right: they are built from the fields).
  if (issues.empty()) {
    std::vector<Eigen::Vector3d> r_O;
    for (const TeamGrasp& g : t.grasps) r_O.push_back(g.frame.r_O_m);
    cooperation::LinkageOptions lo;
    lo.max_condition = v.real("max_condition");
    try {
      t.linkage.emplace(r_O, lo);
    } catch (const cooperation::CooperationError& e) {
      issues.add(path, grasps_line, "grasps", e.what(),
                 "distinct, not collinear grasp points; cond(G) below max_condition");
    }
    const std::vector<double>& I = v.reals("object.inertia_kg_m2");
    const std::vector<double>& P = v.reals("object.inertia_products_kg_m2");
    Eigen::Matrix3d Ic;
    Ic << I[0], P[0], P[1], P[0], I[1], P[2], P[1], P[2], I[2];
    try {
      t.object.emplace(v.real("object.mass_kg"), vec3(v.reals("object.com_m")), Ic);
    } catch (const cooperation::CooperationError& e) {
      issues.add(path, v.line("object.inertia_kg_m2"), "object", e.what(),
                 "a rigid body: inertia positive definite, I_1 + I_2 >= I_3");
    }
  }
  // Internal components by name, zero unless given.
  if (t.linkage) {
    t.w_int_d = cooperation::VecInternal::Zero(t.linkage->internal_size());
    if (internal != nullptr) {
      for (const auto& [key, node] : *internal) {
        const std::string name(key.str());
        int index = -1;
        for (int k = 0; k < t.linkage->internal_size(); ++k)
          if (t.linkage->internal_name(k) == name) index = k;
        const std::string field = "internal." + name;
        const std::size_t line = schema::line_of(node);
        if (index < 0) {
          issues.add(path, line, field,
                     "not an internal component of a " + std::to_string(t.grasps.size()) + "-grasp linkage",
                     names_of(*t.linkage));
          continue;
        }
        const std::optional<double> x = node.value<double>();
        if (!x || !std::isfinite(*x) || std::abs(*x) > 1000.0) {
          issues.add(path, line, field, "not a number in range", "-1000..1000 N or N m");
          continue;
        }
        t.w_int_d(index) = *x;
      }
    }
  }
  issues.throw_if_any();

  t.name = v.text("name");
  t.description = v.text("description");
  t.start_delay_s = v.real("start_delay_s");
  t.hold_start_s = v.real("hold_start_s");
  t.final_hold_s = v.real("final_hold_s");
  cooperation::TeamGains& g = t.gains;
  g.object.kp_1_s2 << Eigen::Vector3d::Constant(v.real("gains.kp_ang_1_s2")),
      Eigen::Vector3d::Constant(v.real("gains.kp_lin_1_s2"));
  g.object.kv_1_s << Eigen::Vector3d::Constant(v.real("gains.kv_ang_1_s")),
      Eigen::Vector3d::Constant(v.real("gains.kv_lin_1_s"));
  g.object.max_lin_accel_m_s2 = v.real("gains.max_lin_accel_m_s2");
  g.object.max_ang_accel_rad_s2 = v.real("gains.max_ang_accel_rad_s2");
  g.kf = v.real("gains.kf");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string k = "segments[" + std::to_string(i) + "]";
    TeamSegment s;
    s.dp_m = vec3(segments[i].reals(k + ".dp_m"));
    s.dyaw_rad = segments[i].real(k + ".dyaw_deg") * kDeg;
    s.duration_s = segments[i].real(k + ".duration_s");
    s.hold_s = segments[i].real(k + ".hold_s");
    t.segments.push_back(s);
  }
  return t;
}

}  // namespace

TeamFile load_team(const std::string& path, std::span<const std::string> known_vehicles) {
  return load_team_from(path, nullptr, known_vehicles);
}

TeamFile load_team_text(const std::string& name, std::string_view text,
                        std::span<const std::string> known_vehicles) {
  return load_team_from(name, &text, known_vehicles);
}

namespace team_schema {
std::string markdown() {
  return schema::markdown_tables({{"", kTop},
                                  {"object", kObject},
                                  {"[[grasps]]", kGrasp},
                                  {"gains", kGains},
                                  {"[[segments]]", kSegment}});
}
}  // namespace team_schema

}  // namespace tandem::team
