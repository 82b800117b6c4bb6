// The vehicle-file schema: every field declared exactly once (STYLE.md 19).
// docs/vehicle-file.md is generated from these tables (tandem-rt --print-schema).
#include <array>
#include <string>
#include <vector>

#include "vehicle/vehicle_config.hpp"

namespace tandem::vehicle::vehicle_schema {
namespace {

using schema::FieldSpec;
using schema::Type;

constexpr std::array<double, 3> kZero3{0.0, 0.0, 0.0};

const std::vector<schema::FieldSpec> kTop{
    {.key = "name",
     .type = Type::kString,
     .description = "vehicle name, [a-z0-9_]+; names the shm regions and LCM channels"},
    {.key = "robot_type",
     .type = Type::kString,
     .def = std::string_view(""),
     .description = "robot-type file this vehicle is read on top of, relative to this file's folder; "
                    "\"\" = none (see Robot types)"},
};

const std::vector<schema::FieldSpec> kRt{
    {.key = "core",
     .type = Type::kInt,
     .def = std::int64_t{1},
     .min = 0,
     .max = 1023,
     .description = "CPU the control thread is pinned to"},
    {.key = "priority",
     .type = Type::kInt,
     .def = std::int64_t{80},
     .min = 1,
     .max = 99,
     .description = "SCHED_FIFO priority of the control thread"},
    {.key = "period_us",
     .type = Type::kInt,
     .unit = "us",
     .def = std::int64_t{1000},
     .min = 100,
     .max = 100000,
     .description = "control period (absolute deadlines)"},
    {.key = "overrun_limit",
     .type = Type::kInt,
     .def = std::int64_t{5},
     .min = 1,
     .max = 1000,
     .description = "consecutive overruns that raise the overrun fault (safe stop)"},
    {.key = "feedback_timeout_ms",
     .type = Type::kInt,
     .unit = "ms",
     .def = std::int64_t{20},
     .min = 2,
     .max = 1000,
     .description = "a drive whose feedback is missing this long (consecutive cycles), or whose newest "
                    "feedback frame is "
                    "this old by its stamp (at least two periods), fires the watchdog: safe stop"},
    {.key = "rights",
     .type = Type::kEnum,
     .def = std::string_view("enforce"),
     .description = "missing RT rights (SCHED_FIFO, affinity, mlockall, dma latency): enforce = refuse to "
                    "start, best_effort = loud warning",
     .choices = {"enforce", "best_effort"}},
    {.key = "cpu_dma_latency_us",
     .type = Type::kInt,
     .unit = "us",
     .def = std::int64_t{0},
     .min = -1,
     .max = 10000,
     .description = "value held on /dev/cpu_dma_latency while running; -1 = do not hold"},
};

const std::vector<schema::FieldSpec> kRobot{
    {.key = "urdf",
     .type = Type::kString,
     .description = "robot URDF, relative to the folder of the file that sets it (robot type or vehicle)"},
    {.key = "operational_frame",
     .type = Type::kString,
     .def = std::string_view("tool"),
     .description = "URDF link whose origin is the operational point"},
    {.key = "armature_kg_m2",
     .type = Type::kFloats,
     .unit = "kg m^2",
     .min = 0,
     .max = 100,
     .description = "reflected rotor inertia per joint (x_b, y_b, theta_b, then the arm's), THEORY 8.3"},
    {.key = "effective_mass_cap_kg",
     .type = Type::kFloat,
     .unit = "kg",
     .def = 0.0,
     .min = 0,
     .max = 1e5,
     .description = "M_max of THEORY 3.3; 0 = 10 x the robot's total mass"},
    {.key = "char_length_m",
     .type = Type::kFloat,
     .unit = "m",
     .def = 0.5,
     .min = 0.01,
     .max = 10,
     .description = "characteristic length scaling angular vs linear rows of Lambda^-1 (THEORY 3.3)"},
    {.key = "q_nominal",
     .type = Type::kFloats,
     .unit = "rad (m for x_b, y_b)",
     .min = -10,
     .max = 10,
     .description = "nominal posture q_0 of the null-space task, per joint (base x, y: unused)"},
    {.key = "sensor_frame",
     .type = Type::kString,
     .def = std::string_view("ft_sensor"),
     .description = "URDF link of the wrist F/T sensor frame"},
    {.key = "wrist_frame",
     .type = Type::kString,
     .def = std::string_view("link6"),
     .description = "URDF link at the wrist centre (base heading, THEORY 6.1)"},
    {.key = "tool_mass_kg",
     .type = Type::kFloat,
     .unit = "kg",
     .def = 0.0,
     .min = 0,
     .max = 50,
     .description =
         "mass the F/T sensor carries (sensor body beyond the gauge + tool): its weight is removed "
         "from the reading"},
    {.key = "tool_com_sensor_m",
     .type = Type::kFloats,
     .unit = "m",
     .def = std::span<const double>(kZero3),
     .min = -1,
     .max = 1,
     .description = "centre of mass of that load in the sensor frame",
     .length = 3},
};

const std::vector<schema::FieldSpec> kLimits{
    {
        .key = "q_min",
        .type = Type::kFloats,
        .unit = "rad (m for x_b, y_b)",
        .min = -1e4,
        .max = 1e4,
        .description = "lower position limit per joint",
    },
    {
        .key = "q_max",
        .type = Type::kFloats,
        .unit = "rad (m for x_b, y_b)",
        .min = -1e4,
        .max = 1e4,
        .description = "upper position limit per joint (> q_min)",
    },
    {
        .key = "dq_max",
        .type = Type::kFloats,
        .unit = "rad/s (m/s)",
        .min = 0,
        .max = 100,
        .description = "speed limit per joint",
    },
    {
        .key = "tau_max",
        .type = Type::kFloats,
        .unit = "N m (N for x_b, y_b)",
        .min = 0,
        .max = 10000,
        .description = "generalized force limit per joint (commands are clamped)",
    },
    {.key = "fstar_linear_max_m_s2",
     .type = Type::kFloat,
     .unit = "m/s^2",
     .def = 10.0,
     .min = 0.1,
     .max = 100,
     .description = "saturation of the linear part of f* (THEORY 4.1)"},
    {.key = "fstar_angular_max_rad_s2",
     .type = Type::kFloat,
     .unit = "rad/s^2",
     .def = 20.0,
     .min = 0.1,
     .max = 200,
     .description = "saturation of the angular part of f* (THEORY 4.1)"},
    {.key = "safe_state",
     .type = Type::kEnum,
     .def = std::string_view("zero_torque_brakes"),
     .description = "what a fault drives the robot to",
     .choices = {"zero_torque_brakes", "joint_damping"}},
    {.key = "safe_damping_Nms_rad",
     .type = Type::kFloat,
     .unit = "N m s/rad",
     .def = 0.0,
     .min = 0,
     .max = 1000,
     .description = "joint damping of the joint_damping safe state"},
    {.key = "posture_band_rad",
     .type = Type::kFloat,
     .unit = "rad",
     .def = 1.0,
     .min = 0.01,
     .max = 10,
     .description = "arm posture deviation, the norm of q_arm - q_arm,nom, above which tandem-rt warns "
                    "(THEORY.md 6.3): the base no longer keeps the arm in its good posture"},
};

std::vector<schema::FieldSpec> make_gain_fields() {
  std::vector<schema::FieldSpec> v;
  for (const gains::GainField& g : gains::kGainFields) {
    v.push_back(schema::FieldSpec{.key = g.name,
                                  .type = Type::kFloat,
                                  .unit = g.unit,
                                  .def = g.default_value,
                                  .min = g.min,
                                  .max = g.max,
                                  .description = g.description,
                                  .live = g.may_change_while_moving});
  }
  return v;
}
const std::vector<schema::FieldSpec> kGains = make_gain_fields();

const std::vector<schema::FieldSpec> kLcm{
    {.key = "url",
     .type = Type::kString,
     .def = std::string_view("udpm://239.255.76.67:7667?ttl=0"),
     .description = "LCM provider URL used by tandem-side"},
    {.key = "telemetry_decimation",
     .type = Type::kInt,
     .def = std::int64_t{1},
     .min = 1,
     .max = 1000,
     .description = "publish every N-th cycle on TANDEM_<NAME>_STATE"},
};

}  // namespace

std::span<const schema::FieldSpec> top() {
  return kTop;
}
std::span<const schema::FieldSpec> rt() {
  return kRt;
}
std::span<const schema::FieldSpec> robot() {
  return kRobot;
}
std::span<const schema::FieldSpec> limits() {
  return kLimits;
}
std::span<const schema::FieldSpec> gains() {
  return kGains;
}
std::span<const schema::FieldSpec> lcm() {
  return kLcm;
}

std::string markdown() {
  std::string s;
  s += "### top level\n\n" + schema::markdown_table("", kTop);
  s += "\n### [rt]\n\n" + schema::markdown_table("rt", kRt);
  s += "\n### [robot]\n\n" + schema::markdown_table("robot", kRobot);
  s += "\n### [limits]\n\n" + schema::markdown_table("limits", kLimits);
  s += "\n### [gains]\n\n" + schema::markdown_table("gains", kGains);
  s += "\n### [lcm]\n\n" + schema::markdown_table("lcm", kLcm);
  return s;
}

}  // namespace tandem::vehicle::vehicle_schema
