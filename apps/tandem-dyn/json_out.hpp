#pragma once
// Minimal JSON writer for tandem-dyn: every number with 17 significant digits
// (exact round trip of a double), matrices as arrays of rows.
#include <Eigen/Core>
#include <string>

namespace tandem::apps::dyn {

class JsonObject {
 public:
  void number(const std::string& key, double v);
  void null(const std::string& key);
  void boolean(const std::string& key, bool v);
  void text(const std::string& key, const std::string& v);
  void vector(const std::string& key, const Eigen::Ref<const Eigen::VectorXd>& v);
  void matrix(const std::string& key, const Eigen::Ref<const Eigen::MatrixXd>& m);
  void strings(const std::string& key, const std::vector<std::string>& v);
  [[nodiscard]] std::string str() const { return out_ + "\n}\n"; }

 private:
  void key_(const std::string& key);
  std::string out_ = "{";
  bool first_ = true;
};

}  // namespace tandem::apps::dyn
