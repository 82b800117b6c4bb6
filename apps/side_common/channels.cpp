#include "apps/side_common/channels.hpp"

#include <cctype>

namespace tandem::apps {

std::string channel(std::string_view vehicle, std::string_view suffix) {
  std::string out = "TANDEM_";
  for (const char c : vehicle) {
    out.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  }
  out += '_';
  out += suffix;
  return out;
}

}  // namespace tandem::apps
