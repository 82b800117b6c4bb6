#pragma once
// Configuration errors (STYLE.md 13): thrown before the RT thread starts,
// never on the cycle path. A loader collects every problem of a file into a
// ConfigIssues list and throws once, so an engineer sees all of them at once,
// each as `file:line: field: reason (allowed: ...)`.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "error/error.hpp"

namespace tandem::schema {

/// Base of the configuration error hierarchy: what() is the full report.
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& what) : Error(ErrorKind::kConfig, what) {}
};

struct ConfigIssue {
  std::string file;      ///< path as given by the user
  std::size_t line = 0;  ///< 1-based; 0 = whole file / unknown
  std::string field;     ///< dotted path, e.g. "rt.priority" or "nodes.j1.cob_id_rpdo"
  std::string reason;    ///< e.g. "out of range: 120"
  std::string allowed;   ///< e.g. "1..99" (empty: not applicable)

  /// `file:line: field: reason (allowed: ...)`.
  [[nodiscard]] std::string format() const;
};

/// Collects issues while a file is checked; throw_if_any() reports them all.
class ConfigIssues {
 public:
  void add(ConfigIssue issue) { issues_.push_back(std::move(issue)); }
  void add(const std::string& file, std::size_t line, const std::string& field, const std::string& reason,
           const std::string& allowed = {}) {
    issues_.push_back(ConfigIssue{file, line, field, reason, allowed});
  }
  [[nodiscard]] bool empty() const noexcept { return issues_.empty(); }
  [[nodiscard]] std::size_t size() const noexcept { return issues_.size(); }
  [[nodiscard]] const std::vector<ConfigIssue>& items() const noexcept { return issues_; }

  /// One line per issue, in the order they were found.
  [[nodiscard]] std::string report() const;

  /// @throws ConfigError with report() if any issue was added.
  void throw_if_any() const;

 private:
  std::vector<ConfigIssue> issues_;
};

}  // namespace tandem::schema
