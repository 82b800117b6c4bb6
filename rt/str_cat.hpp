#pragma once
// Message building for configuration-time errors. Concatenating through one
// reserved string also sidesteps GCC 12's false -Wrestrict on
// `"literal" + std::string` at -O3 (GCC bug 105329). Not RT-safe.
#include <initializer_list>
#include <string>
#include <string_view>

namespace tandem::rt {

[[nodiscard]] inline std::string str_cat(std::initializer_list<std::string_view> parts) {
  std::size_t n = 0;
  for (const auto p : parts) n += p.size();
  std::string s;
  s.reserve(n);
  for (const auto p : parts) s.append(p);
  return s;
}

}  // namespace tandem::rt
