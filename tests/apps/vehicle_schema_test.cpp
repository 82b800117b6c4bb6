// The schema API on its own, as another section's loader would use it.
#include "schema/schema.hpp"

#include <gtest/gtest.h>

#include "tests/apps/vehicle_test_util.hpp"
#include "vehicle/vehicle_config.hpp"

namespace tandem::schema {
namespace {

const std::vector<schema::FieldSpec> kNode{
    {.key = "bus", .type = Type::kString, .description = "bus name"},
    {.key = "node_id", .type = Type::kInt, .min = 1, .max = 127, .description = "CANopen node id"},
    {.key = "mode", .type = Type::kEnum, .def = std::string_view("cst"), .choices = {"cst", "csp"}},
    {.key = "gear", .type = Type::kFloat, .def = 1.0, .min = -1000, .max = 1000},
};

TEST(Schema, ChecksASubTableWithItsOwnFields) {
  const toml::table doc =
      toml::parse("[nodes.j1]\nbus = \"can0\"\nnode_id = 200\nextra = 1\n\n[nodes.j2]\nbus = 4\n");
  schema::ConfigIssues issues;
  const Context ctx{"veh.toml", &issues};
  Values v;
  for (const char* node : {"j1", "j2"}) {
    const std::string prefix = std::string("nodes.") + node;
    schema::check_table(doc.at_path(prefix).as_table(), prefix, kNode, ctx, v,
                        std::vector<std::string_view>{"extra"});
  }
  ASSERT_EQ(issues.size(), 3u) << issues.report();
  EXPECT_EQ(issues.items()[0].format(), "veh.toml:3: nodes.j1.node_id: out of range: 200 (allowed: 1..127)");
  EXPECT_EQ(issues.items()[1].format(), "veh.toml:7: nodes.j2.bus: wrong type: integer, expected string");
  EXPECT_EQ(issues.items()[2].format(),
            "veh.toml:6: nodes.j2.node_id: missing required field (integer) (allowed: 1..127)");
  EXPECT_EQ(v.text("nodes.j1.mode"), "cst");
  EXPECT_EQ(v.line("nodes.j1.bus"), 2u);
  EXPECT_EQ(v.line("nodes.j1.mode"), 0u) << "defaults have no line";
  EXPECT_THROW((void)v.real("nodes.j1.bus"), std::bad_variant_access);
  EXPECT_THROW((void)v.text("nodes.j9.bus"), std::logic_error);
}

TEST(Schema, AbsentSectionReportsOnlyRequiredFields) {
  schema::ConfigIssues issues;
  Values v;
  schema::check_table(nullptr, "nodes.j3", kNode, Context{"veh.toml", &issues}, v);
  ASSERT_EQ(issues.size(), 2u) << issues.report();
  EXPECT_EQ(issues.items()[0].format(), "veh.toml: nodes.j3.bus: missing required field (string)");
  EXPECT_DOUBLE_EQ(v.real("nodes.j3.gear"), 1.0);
}

TEST(Schema, MarkdownListsEveryVehicleField) {
  const std::string md = vehicle::vehicle_schema::markdown();
  for (const auto& table : {vehicle::vehicle_schema::top(), vehicle::vehicle_schema::rt(),
                            vehicle::vehicle_schema::robot(), vehicle::vehicle_schema::limits(),
                            vehicle::vehicle_schema::gains(), vehicle::vehicle_schema::lcm()}) {
    for (const schema::FieldSpec& f : table) {
      EXPECT_NE(md.find(std::string(f.key) + "` |"), std::string::npos) << f.key;
    }
  }
  EXPECT_NE(md.find("| `rt.priority` | integer |  | 80 | 1..99 | no |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `gains.task_kp_lin_1_s2` | float | 1/s^2 | 400 | 0..2500 | yes |"), std::string::npos)
      << md;
}

TEST(Schema, EveryDefaultIsInsideItsRange) {
  for (const auto& table :
       {vehicle::vehicle_schema::rt(), vehicle::vehicle_schema::robot(), vehicle::vehicle_schema::limits(),
        vehicle::vehicle_schema::gains(), vehicle::vehicle_schema::lcm()}) {
    for (const schema::FieldSpec& f : table) {
      if (const auto* i = std::get_if<std::int64_t>(&f.def)) {
        EXPECT_TRUE(static_cast<double>(*i) >= f.min && static_cast<double>(*i) <= f.max) << f.key;
      } else if (const auto* d = std::get_if<double>(&f.def)) {
        EXPECT_TRUE(*d >= f.min && *d <= f.max) << f.key;
      } else if (const auto* a = std::get_if<std::span<const double>>(&f.def)) {
        EXPECT_EQ(a->size(), f.length) << f.key;
        for (double x : *a) EXPECT_TRUE(x >= f.min && x <= f.max) << f.key;
      } else if (const auto* s = std::get_if<std::string_view>(&f.def);
                 s != nullptr && f.type == Type::kEnum) {
        EXPECT_NE(std::find(f.choices.begin(), f.choices.end(), *s), f.choices.end()) << f.key;
      }
    }
  }
}

TEST(Schema, DocumentationIsGeneratedFromTheSchema) {
  const std::string doc = testing::read_text("docs/vehicle-file.md");
  ASSERT_FALSE(doc.empty());
  EXPECT_NE(doc.find(vehicle::vehicle_schema::markdown()), std::string::npos)
      << "docs/vehicle-file.md is stale: regenerate its Fields section with tandem-rt --print-schema";
}

}  // namespace
}  // namespace tandem::schema
