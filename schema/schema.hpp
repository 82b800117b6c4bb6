#pragma once
// Declarative config schema (STYLE.md 19): every field of a TOML table is
// declared once, as a row of a FieldSpec table (name, type, unit, default,
// min, max, description, whether it may change while moving). check_table()
// validates one TOML table against such a table, reports EVERY problem into a
// ConfigIssues list (`file:line: field: reason (allowed: ...)`), treats keys
// the table does not declare as errors, and returns the resolved values
// (defaults filled in). Loaders of other sections (e.g. [buses]/[nodes]) reuse
// the same functions with their own FieldSpec tables.
//
// Configuration time only; nothing here is RT-safe.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "schema/config_error.hpp"

namespace tandem::schema {

enum class Type {
  kInt,     ///< TOML integer
  kFloat,   ///< TOML float or integer
  kBool,    ///< TOML boolean
  kString,  ///< TOML string
  kEnum,    ///< TOML string, one of FieldSpec::choices
  kFloats,  ///< TOML array of floats/integers, FieldSpec::length elements (0: any)
};

[[nodiscard]] std::string_view type_name(Type t) noexcept;

/// A resolved value: exactly the alternative that matches the field's Type.
using Value = std::variant<std::monostate, std::int64_t, double, bool, std::string, std::vector<double>>;

/// A declared default; non-owning so field tables can be constant data.
using Default =
    std::variant<std::monostate, std::int64_t, double, bool, std::string_view, std::span<const double>>;

/// One declared field. `def` = std::monostate means "required, no default".
/// min/max apply to kInt, kFloat and to every element of kFloats.
struct FieldSpec {
  std::string_view key{};  ///< key inside its table, e.g. "priority"
  Type type = Type::kFloat;
  std::string_view unit{};  ///< e.g. "us", "1/s^2", "" for dimensionless
  Default def{};            ///< default; monostate = required
  double min = 0.0;
  double max = 0.0;
  std::string_view description{};
  bool live = false;                        ///< may change while the robot moves (gains)
  std::vector<std::string_view> choices{};  ///< kEnum only
  std::size_t length = 0;                   ///< kFloats only; 0 = any length
};

/// "1..99", "one of: a, b", "9 floats in -3.2..3.2", ... (used in messages and docs).
[[nodiscard]] std::string allowed_text(const FieldSpec& f);
/// The default as TOML text ("80", "\"enforce\"", "[0, 0]"); "(required)" if none.
[[nodiscard]] std::string default_text(const FieldSpec& f);

/// Values of one checked table, keyed by the full dotted name ("rt.priority").
/// A field that had an issue holds its default (or a zero value of its type),
/// so a loader can keep checking and report everything before it throws.
class Values {
 public:
  void set(std::string key, Value v, std::size_t line, std::string file = {}) {
    lines_[key] = line;
    files_[key] = std::move(file);
    values_[std::move(key)] = std::move(v);
  }
  /// @throws std::logic_error if `key` was not declared or has another type
  /// (a programming error, not a config error).
  [[nodiscard]] std::int64_t integer(const std::string& key) const;
  [[nodiscard]] double real(const std::string& key) const;
  [[nodiscard]] bool boolean(const std::string& key) const;
  [[nodiscard]] const std::string& text(const std::string& key) const;
  [[nodiscard]] const std::vector<double>& reals(const std::string& key) const;
  /// Source line of the value (0 if it came from the default).
  [[nodiscard]] std::size_t line(const std::string& key) const;
  /// File the value was read from: in a merged document (a vehicle file on
  /// its robot type) not every value comes from the file that was loaded.
  /// check_table() gives a default the context's file; "" if never set.
  [[nodiscard]] const std::string& file(const std::string& key) const;
  [[nodiscard]] bool has(const std::string& key) const { return values_.count(key) != 0; }

 private:
  [[nodiscard]] const Value& at(const std::string& key) const;
  std::map<std::string, Value> values_;
  std::map<std::string, std::size_t> lines_;
  std::map<std::string, std::string> files_;
};

/// Where issues go: the file name used in messages and the collector.
struct Context {
  std::string file;
  ConfigIssues* issues = nullptr;
};

/// Checks `table` (the TOML table at dotted path `prefix`, "" for the root)
/// against `fields`: type, range, choices, length, required; keys not in
/// `fields` and not in `extra_keys` are reported as unknown. A null `table`
/// means the section is absent (every required field is reported missing).
/// Resolved values are stored into `out` under "prefix.key".
void check_table(const toml::table* table, std::string_view prefix, std::span<const FieldSpec> fields,
                 const Context& ctx, Values& out, std::span<const std::string_view> extra_keys = {});

/// The table under `key` of `parent` (`dotted` = its full name in messages);
/// null if absent, or if it is not a table, which is reported as an issue.
[[nodiscard]] const toml::table* section(const toml::table& parent, std::string_view key,
                                         const std::string& dotted, const Context& ctx);

/// An array of tables `[[dotted]]` under `key` of `parent`: each element
/// checked against `fields` (as "dotted[i].key"); empty if absent. An
/// element or array of another type is reported as an issue.
[[nodiscard]] std::vector<Values> check_array(const toml::table& parent, std::string_view key,
                                              const std::string& dotted, std::span<const FieldSpec> fields,
                                              const Context& ctx);

/// 1-based source line of a node (0 if unknown).
[[nodiscard]] std::size_t line_of(const toml::node& node) noexcept;

/// The file a node was parsed from (its source path), or `ctx.file` for a
/// node without one: a merged document holds nodes of several files, and a
/// message must name the file that holds the line it gives.
[[nodiscard]] const std::string& file_of(const toml::node& node, const Context& ctx) noexcept;

/// Parses a TOML file (its nodes' source path is `ctx.file`). A syntax error
/// becomes one issue with its line and returns null; a missing/unreadable
/// file likewise. Mutable, so that a loader can merge documents.
/// The same for text held in memory (a file received over the network):
/// `ctx.file` names it in the messages.
[[nodiscard]] std::shared_ptr<toml::table> parse_text(const Context& ctx, std::string_view text);
[[nodiscard]] std::shared_ptr<toml::table> parse_file(const Context& ctx);

/// Markdown table of `fields` (key, type, unit, default, allowed, live, description),
/// so the documentation is generated from the one declaration.
[[nodiscard]] std::string markdown_table(std::string_view prefix, std::span<const FieldSpec> fields);

/// One table of a file's documentation: its prefix and fields.
struct DocSection {
  std::string_view prefix;
  std::span<const FieldSpec> fields;
};
/// markdown_table() of each section, separated by a blank line.
[[nodiscard]] std::string markdown_tables(std::initializer_list<DocSection> sections);

}  // namespace tandem::schema
