#include "schema/config_error.hpp"

namespace tandem::schema {

std::string ConfigIssue::format() const {
  // Appends only: GCC 12 at -O3 reports a false -Wrestrict on
  // `s += "literal" + std::string` (GCC bug 105329).
  std::string s = file;
  if (line != 0) s.append(":").append(std::to_string(line));
  s.append(": ");
  if (!field.empty()) s.append(field).append(": ");
  s.append(reason);
  if (!allowed.empty()) s.append(" (allowed: ").append(allowed).append(")");
  return s;
}

std::string ConfigIssues::report() const {
  std::string s;
  for (const auto& i : issues_) {
    if (!s.empty()) s += '\n';
    s += i.format();
  }
  return s;
}

void ConfigIssues::throw_if_any() const {
  if (!issues_.empty()) throw ConfigError(report());
}

}  // namespace tandem::schema
