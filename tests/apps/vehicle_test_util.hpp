#pragma once
// Writes vehicle files into a fresh temporary folder laid out like config/
// (vehicles/<file>, robots/xr4000_puma560.urdf) so tests do not depend on
// the real URDF.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tandem::apps::testing {

class VehicleDir {
 public:
  VehicleDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "tandem-vehicle-XXXXXX").string();
    root_ = ::mkdtemp(tmpl.data());
    std::filesystem::create_directories(root_ / "vehicles");
    std::filesystem::create_directories(root_ / "robots");
    std::ofstream(root_ / "robots" / "xr4000_puma560.urdf") << "<robot name=\"placeholder\"/>\n";
  }
  ~VehicleDir() { std::filesystem::remove_all(root_); }
  VehicleDir(const VehicleDir&) = delete;
  VehicleDir& operator=(const VehicleDir&) = delete;

  /// Writes `text` as vehicles/<name> and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = root_ / "vehicles" / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  std::filesystem::path root_;
};

/// The shipped vehicle file's text (tests run from the project root).
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace tandem::apps::testing
