#pragma once
// Command-line value parsing shared by the tools. Errors are one line naming
// the option, the offending text and what was expected.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "error/error.hpp"

namespace tandem::schema {

class UsageError : public Error {
 public:
  explicit UsageError(const std::string& what) : Error(ErrorKind::kUsage, what) {}
};

/// Parses "v1,v2,..." into finite doubles. When expected_len is non-zero the
/// count must match. @throws UsageError naming `option` on empty items,
/// trailing garbage, NaN/inf or a wrong count.
[[nodiscard]] std::vector<double> parse_doubles(std::string_view text, std::string_view option,
                                                std::size_t expected_len = 0);

}  // namespace tandem::schema
