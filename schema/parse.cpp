#include "schema/parse.hpp"

#include <charconv>
#include <cmath>

namespace tandem::schema {

std::vector<double> parse_doubles(std::string_view text, std::string_view option, std::size_t expected_len) {
  std::vector<double> out;
  const std::string opt(option);
  if (text.empty()) throw UsageError(opt + ": empty value (expected comma-separated numbers)");
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item =
        text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size()) {
      throw UsageError(opt + ": item " + std::to_string(out.size() + 1) + " '" + std::string(item) +
                       "' is not a number");
    }
    if (!std::isfinite(v)) {
      throw UsageError(opt + ": item " + std::to_string(out.size() + 1) + " is not finite");
    }
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (expected_len != 0 && out.size() != expected_len) {
    throw UsageError(opt + ": expected " + std::to_string(expected_len) + " values, got " +
                     std::to_string(out.size()));
  }
  return out;
}

}  // namespace tandem::schema
