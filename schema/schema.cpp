#include "schema/schema.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tandem::schema {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string join_name(std::string_view prefix, std::string_view key) {
  std::string s(prefix);
  if (!s.empty()) s += '.';
  s += key;
  return s;
}

Value to_value(const Default& d) {
  struct V {
    Value operator()(std::monostate) const { return std::monostate{}; }
    Value operator()(std::int64_t v) const { return v; }
    Value operator()(double v) const { return v; }
    Value operator()(bool v) const { return v; }
    Value operator()(std::string_view v) const { return std::string(v); }
    Value operator()(std::span<const double> v) const { return std::vector<double>(v.begin(), v.end()); }
  };
  return std::visit(V{}, d);
}

Value zero_of(Type t) {
  switch (t) {
    case Type::kInt:
      return std::int64_t{0};
    case Type::kFloat:
      return 0.0;
    case Type::kBool:
      return false;
    case Type::kString:
    case Type::kEnum:
      return std::string{};
    case Type::kFloats:
      return std::vector<double>{};
  }
  return std::monostate{};
}

std::string_view node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    default:
      return "date/time";
  }
}

bool in_range(const FieldSpec& f, double v) {
  return v >= f.min && v <= f.max;
}

/// Converts `node` to the field's type; adds an issue and returns false if it cannot.
bool convert(const toml::node& node, const FieldSpec& f, const std::string& name, const Context& ctx,
             Value& out) {
  const std::size_t line = line_of(node);
  const std::string& file = file_of(node, ctx);
  auto wrong_type = [&] {
    ctx.issues->add(file, line, name,
                    std::string("wrong type: ")
                        .append(node_type_name(node))
                        .append(", expected ")
                        .append(type_name(f.type)),
                    allowed_text(f));
    return false;
  };
  auto out_of_range = [&](const std::string& shown) {
    ctx.issues->add(file, line, name, "out of range: " + shown, allowed_text(f));
    return false;
  };
  switch (f.type) {
    case Type::kInt: {
      const auto v = node.value_exact<std::int64_t>();
      if (!v) return wrong_type();
      if (!in_range(f, static_cast<double>(*v))) return out_of_range(std::to_string(*v));
      out = *v;
      return true;
    }
    case Type::kFloat: {
      if (!node.is_number()) return wrong_type();
      const double v = *node.value<double>();
      if (!std::isfinite(v) || !in_range(f, v)) return out_of_range(num(v));
      out = v;
      return true;
    }
    case Type::kBool: {
      const auto v = node.value_exact<bool>();
      if (!v) return wrong_type();
      out = *v;
      return true;
    }
    case Type::kString:
    case Type::kEnum: {
      const auto v = node.value_exact<std::string>();
      if (!v) return wrong_type();
      if (f.type == Type::kEnum && std::find(f.choices.begin(), f.choices.end(), *v) == f.choices.end()) {
        ctx.issues->add(file, line, name, "invalid value: \"" + *v + "\"", allowed_text(f));
        return false;
      }
      out = *v;
      return true;
    }
    case Type::kFloats: {
      const toml::array* arr = node.as_array();
      if (arr == nullptr) return wrong_type();
      if (f.length != 0 && arr->size() != f.length) {
        ctx.issues->add(file, line, name, "wrong length: " + std::to_string(arr->size()) + " elements",
                        allowed_text(f));
        return false;
      }
      std::vector<double> v;
      bool ok = true;
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::node& e = *arr->get(i);
        const std::string ename = name + "[" + std::to_string(i) + "]";
        if (!e.is_number()) {
          ctx.issues->add(file, line, ename,
                          std::string("wrong type: ").append(node_type_name(e)).append(", expected float"),
                          allowed_text(f));
          ok = false;
          continue;
        }
        const double x = *e.value<double>();
        if (!std::isfinite(x) || !in_range(f, x)) {
          ctx.issues->add(file, line, ename, "out of range: " + num(x), allowed_text(f));
          ok = false;
        }
        v.push_back(x);
      }
      if (!ok) return false;
      out = std::move(v);
      return true;
    }
  }
  return wrong_type();
}

}  // namespace

std::string_view type_name(Type t) noexcept {
  switch (t) {
    case Type::kInt:
      return "integer";
    case Type::kFloat:
      return "float";
    case Type::kBool:
      return "boolean";
    case Type::kString:
      return "string";
    case Type::kEnum:
      return "string (enum)";
    case Type::kFloats:
      return "array of floats";
  }
  return "?";
}

std::string allowed_text(const FieldSpec& f) {
  switch (f.type) {
    case Type::kInt:
    case Type::kFloat:
      return num(f.min) + ".." + num(f.max);
    case Type::kBool:
      return "true, false";
    case Type::kString:
      return "";
    case Type::kEnum: {
      std::string s = "one of: ";
      for (std::size_t i = 0; i < f.choices.size(); ++i) {
        if (i != 0) s += ", ";
        s += f.choices[i];
      }
      return s;
    }
    case Type::kFloats: {
      std::string s = f.length != 0 ? std::to_string(f.length) + " floats" : std::string("floats");
      return s + " in " + num(f.min) + ".." + num(f.max);
    }
  }
  return "";
}

std::string default_text(const FieldSpec& f) {
  struct V {
    std::string operator()(std::monostate) const { return "(required)"; }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return num(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(std::string_view v) const { return std::string("\"").append(v).append("\""); }
    std::string operator()(std::span<const double> v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s.append(i != 0 ? ", " : "").append(num(v[i]));
      return s + "]";
    }
  };
  return std::visit(V{}, f.def);
}

const Value& Values::at(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("schema: no value for undeclared field " + key);
  return it->second;
}

std::int64_t Values::integer(const std::string& key) const {
  return std::get<std::int64_t>(at(key));
}
double Values::real(const std::string& key) const {
  return std::get<double>(at(key));
}
bool Values::boolean(const std::string& key) const {
  return std::get<bool>(at(key));
}
const std::string& Values::text(const std::string& key) const {
  return std::get<std::string>(at(key));
}
const std::vector<double>& Values::reals(const std::string& key) const {
  return std::get<std::vector<double>>(at(key));
}
std::size_t Values::line(const std::string& key) const {
  const auto it = lines_.find(key);
  return it == lines_.end() ? 0 : it->second;
}
const std::string& Values::file(const std::string& key) const {
  static const std::string kNone;
  const auto it = files_.find(key);
  return it == files_.end() ? kNone : it->second;
}

std::size_t line_of(const toml::node& node) noexcept {
  return static_cast<std::size_t>(node.source().begin.line);
}

const std::string& file_of(const toml::node& node, const Context& ctx) noexcept {
  const auto& path = node.source().path;
  return path != nullptr && !path->empty() ? *path : ctx.file;
}

std::vector<Values> check_array(const toml::table& parent, std::string_view key, const std::string& dotted,
                                std::span<const FieldSpec> fields, const Context& ctx) {
  std::vector<Values> out;
  const toml::node* n = parent.get(key);
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr) {
    ctx.issues->add(file_of(*n, ctx), line_of(*n), dotted,
                    "wrong type: expected an array of tables [[" + dotted + "]]");
    return out;
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string item = dotted + "[" + std::to_string(i) + "]";
    const toml::table* t = (*a)[i].as_table();
    if (t == nullptr) {
      ctx.issues->add(file_of((*a)[i], ctx), line_of((*a)[i]), item, "wrong type: expected a table");
      continue;
    }
    Values v;
    check_table(t, item, fields, ctx, v);
    out.push_back(std::move(v));
  }
  return out;
}

const toml::table* section(const toml::table& parent, std::string_view key, const std::string& dotted,
                           const Context& ctx) {
  const toml::node* n = parent.get(key);
  if (n == nullptr) return nullptr;
  if (const toml::table* t = n->as_table()) return t;
  ctx.issues->add(file_of(*n, ctx), line_of(*n), dotted, "wrong type: expected a table [" + dotted + "]");
  return nullptr;
}

void check_table(const toml::table* table, std::string_view prefix, std::span<const FieldSpec> fields,
                 const Context& ctx, Values& out, std::span<const std::string_view> extra_keys) {
  const std::size_t table_line = table != nullptr ? line_of(*table) : 0;
  const std::string& table_file = table != nullptr ? file_of(*table, ctx) : ctx.file;
  for (const FieldSpec& f : fields) {
    const std::string name = join_name(prefix, f.key);
    const toml::node* node = table != nullptr ? table->get(f.key) : nullptr;
    Value v = std::holds_alternative<std::monostate>(f.def) ? zero_of(f.type) : to_value(f.def);
    std::size_t line = 0;
    std::string file = ctx.file;
    if (node == nullptr) {
      if (std::holds_alternative<std::monostate>(f.def)) {
        ctx.issues->add(table_file, table_line, name,
                        std::string("missing required field (").append(type_name(f.type)).append(")"),
                        allowed_text(f));
      }
    } else {
      line = line_of(*node);
      file = file_of(*node, ctx);
      Value converted;
      if (convert(*node, f, name, ctx, converted)) v = std::move(converted);
    }
    out.set(name, std::move(v), line, std::move(file));
  }
  if (table == nullptr) return;
  for (const auto& [key, node] : *table) {
    const std::string_view k = key.str();
    const bool declared =
        std::any_of(fields.begin(), fields.end(), [&](const FieldSpec& f) { return f.key == k; });
    const bool extra = std::find(extra_keys.begin(), extra_keys.end(), k) != extra_keys.end();
    if (!declared && !extra) {
      std::string known;
      for (const FieldSpec& f : fields) known.append(known.empty() ? "" : ", ").append(f.key);
      for (const std::string_view e : extra_keys) known.append(known.empty() ? "" : ", ").append(e);
      ctx.issues->add(file_of(node, ctx), line_of(node), join_name(prefix, k), "unknown key", known);
    }
  }
}

std::shared_ptr<toml::table> parse_file(const Context& ctx) {
  try {
    return std::make_shared<toml::table>(toml::parse_file(ctx.file));
  } catch (const toml::parse_error& e) {
    ctx.issues->add(ctx.file, static_cast<std::size_t>(e.source().begin.line), "",
                    std::string("syntax error: ").append(e.description()));
    return nullptr;
  }
}

std::shared_ptr<toml::table> parse_text(const Context& ctx, std::string_view text) {
  try {
    return std::make_shared<toml::table>(toml::parse(text, ctx.file));
  } catch (const toml::parse_error& e) {
    ctx.issues->add(ctx.file, static_cast<std::size_t>(e.source().begin.line), "",
                    std::string("syntax error: ").append(e.description()));
    return nullptr;
  }
}

std::string markdown_table(std::string_view prefix, std::span<const FieldSpec> fields) {
  std::string s =
      "| field | type | unit | default | allowed | live | description |\n|---|---|---|---|---|---|---|\n";
  for (const FieldSpec& f : fields) {
    s.append("| `")
        .append(join_name(prefix, f.key))
        .append("` | ")
        .append(type_name(f.type))
        .append(" | ")
        .append(f.unit)
        .append(" | ")
        .append(default_text(f))
        .append(" | ")
        .append(allowed_text(f))
        .append(" | ")
        .append(f.live ? "yes" : "no")
        .append(" | ")
        .append(f.description)
        .append(" |\n");
  }
  return s;
}

std::string markdown_tables(std::initializer_list<DocSection> sections) {
  std::string md;
  for (const DocSection& d : sections) {
    if (!md.empty()) md += "\n";
    md += markdown_table(d.prefix, d.fields);
  }
  return md;
}

}  // namespace tandem::schema
