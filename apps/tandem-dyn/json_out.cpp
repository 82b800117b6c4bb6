#include "apps/tandem-dyn/json_out.hpp"

#include <cmath>
#include <cstdio>

namespace tandem::apps::dyn {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no inf/NaN
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string row(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

}  // namespace

void JsonObject::key_(const std::string& key) {
  out_ += first_ ? "\n  " : ",\n  ";
  first_ = false;
  out_ += quoted(key) + ": ";
}

void JsonObject::number(const std::string& key, double v) {
  key_(key);
  out_ += num(v);
}
void JsonObject::null(const std::string& key) {
  key_(key);
  out_ += "null";
}
void JsonObject::boolean(const std::string& key, bool v) {
  key_(key);
  out_ += v ? "true" : "false";
}
void JsonObject::text(const std::string& key, const std::string& v) {
  key_(key);
  out_ += quoted(v);
}
void JsonObject::vector(const std::string& key, const Eigen::Ref<const Eigen::VectorXd>& v) {
  key_(key);
  out_ += row(v);
}
void JsonObject::matrix(const std::string& key, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  key_(key);
  out_ += "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out_ += r ? ",\n    " : "\n    ";
    out_ += row(m.row(r).transpose());
  }
  out_ += "]";
}
void JsonObject::strings(const std::string& key, const std::vector<std::string>& v) {
  key_(key);
  out_ += "[";
  for (std::size_t i = 0; i < v.size(); ++i) out_ += (i ? ", " : "") + quoted(v[i]);
  out_ += "]";
}

}  // namespace tandem::apps::dyn
