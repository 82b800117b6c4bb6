#pragma once
// tandem-dyn's output object: keys in insertion order, numbers as the
// shortest text that reads back to the same double (nlohmann_json),
// non-finite numbers as null (JSON has no inf/NaN), matrices as arrays of rows.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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
  /// Text that is not UTF-8 (a path, say) is written with U+FFFD in place
  /// of the bad bytes rather than refused.
  [[nodiscard]] std::string str() const {
    return out_.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  }

 private:
  nlohmann::ordered_json out_ = nlohmann::ordered_json::object();
};

}  // namespace tandem::apps::dyn
