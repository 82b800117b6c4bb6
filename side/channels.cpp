#include "side/channels.hpp"

#include <cctype>
#include <cstdlib>

namespace tandem::side {

std::string channel(std::string_view vehicle, std::string_view suffix) {
  std::string out = "TANDEM_";
  for (const char c : vehicle) {
    out.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  }
  out += '_';
  out += suffix;
  return out;
}

std::string default_gains_key_path(std::string_view vehicle) {
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr ? home : ".") + "/.config/tandem/keys/" + std::string(vehicle) + ".key";
}

}  // namespace tandem::side
