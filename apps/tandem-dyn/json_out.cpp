#include "apps/tandem-dyn/json_out.hpp"

#include <cmath>

namespace tandem::apps::dyn {
namespace {

nlohmann::ordered_json num(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr;
}

nlohmann::ordered_json row(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::ordered_json r = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) r.push_back(num(v[i]));
  return r;
}

}  // namespace

void JsonObject::number(const std::string& key, double v) {
  out_[key] = num(v);
}
void JsonObject::null(const std::string& key) {
  out_[key] = nullptr;
}
void JsonObject::boolean(const std::string& key, bool v) {
  out_[key] = v;
}
void JsonObject::text(const std::string& key, const std::string& v) {
  out_[key] = v;
}
void JsonObject::vector(const std::string& key, const Eigen::Ref<const Eigen::VectorXd>& v) {
  out_[key] = row(v);
}
void JsonObject::matrix(const std::string& key, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(row(m.row(r).transpose()));
  out_[key] = std::move(rows);
}
void JsonObject::strings(const std::string& key, const std::vector<std::string>& v) {
  out_[key] = v;
}

}  // namespace tandem::apps::dyn
