#include "vehicle/robot_type.hpp"

#include <filesystem>
#include <string>
#include <string_view>

#include "schema/merge.hpp"

namespace tandem::vehicle {
namespace {

constexpr const char* kWhere = "a robot-type file, relative to the vehicle file's folder";

/// Keys a robot-type file may not hold, and why.
struct PerVehicleKey {
  std::string_view key;
  std::string_view why;
};
constexpr PerVehicleKey kNotInType[] = {
    {"name", "a name is per vehicle"},
    {"robot_type", "robot types do not chain"},
};

/// The type file, parsed with its own path so that its nodes name it; null
/// (and one issue at the vehicle file's `robot_type` line) if it cannot be.
std::shared_ptr<toml::table> parse_type_file(const std::string& type_path, const toml::node& at,
                                             const schema::Context& ctx) {
  const std::size_t line = schema::line_of(at);
  if (!std::filesystem::is_regular_file(type_path)) {
    ctx.issues->add(ctx.file, line, "robot_type", "robot-type file not found: " + type_path, kWhere);
    return nullptr;
  }
  try {
    return std::make_shared<toml::table>(toml::parse_file(type_path));
  } catch (const toml::parse_error& e) {
    std::string reason = "robot-type file " + type_path;
    if (e.source().begin.line != 0) {
      reason.append(":").append(std::to_string(e.source().begin.line)).append(": syntax error: ");
    } else {
      reason.append(": cannot read: ");
    }
    reason.append(e.description());
    ctx.issues->add(ctx.file, line, "robot_type", reason);
    return nullptr;
  }
}

}  // namespace

std::shared_ptr<toml::table> load_vehicle_document(const schema::Context& ctx) {
  std::shared_ptr<toml::table> doc = schema::parse_file(ctx);
  if (doc == nullptr) return nullptr;
  const toml::node* named = doc->get("robot_type");
  // Not a string: the schema check of the vehicle file reports it.
  const auto* relative = named != nullptr ? named->as_string() : nullptr;
  if (relative == nullptr || relative->get().empty()) return doc;

  const std::string type_path =
      (std::filesystem::path(ctx.file).parent_path() / relative->get()).lexically_normal().string();
  std::shared_ptr<toml::table> type = parse_type_file(type_path, *named, ctx);
  if (type == nullptr) return nullptr;
  for (const PerVehicleKey& k : kNotInType) {
    if (const toml::node* n = type->get(k.key)) {
      ctx.issues->add(type_path, schema::line_of(*n), std::string(k.key),
                      std::string("not allowed in a robot-type file: ").append(k.why),
                      "only in the vehicle file");
      type->erase(k.key);
    }
  }
  // A vehicle refitted with other drives: its node of another type replaces
  // the type's node whole (the CiA 402 PDO keys of a type's drive mean
  // nothing to an MIT actuator), rather than merging key by key.
  const toml::table* mine = doc->get_as<toml::table>("nodes");
  toml::table* theirs = type->get_as<toml::table>("nodes");
  if (mine != nullptr && theirs != nullptr) {
    for (auto&& [name, node] : *mine) {
      const toml::table* m = node.as_table();
      const toml::table* t = theirs->get_as<toml::table>(name.str());
      if (m == nullptr || t == nullptr) continue;
      // A node without `type` is a CiA 402 arm drive (vehicle_can.cpp's default).
      const auto type_of = [](const toml::table& n) {
        const toml::node* k = n.get("type");
        return k != nullptr ? k->value_or(std::string{}) : std::string("cia402_cst");
      };
      if (m->get("type") != nullptr && type_of(*m) != type_of(*t)) theirs->erase(name.str());
    }
  }
  schema::merge_under(*doc, *type);
  return doc;
}

}  // namespace tandem::vehicle
