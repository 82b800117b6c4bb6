#pragma once
// Writes vehicle files into a fresh temporary folder laid out like config/
// (vehicles/<file>, robot_types/<file>, robots/xr4000_puma560.urdf) so tests
// do not depend on the real URDF.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tandem::testing {

class VehicleDir {
 public:
  VehicleDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "tandem-vehicle-XXXXXX").string();
    root_ = ::mkdtemp(tmpl.data());
    std::filesystem::create_directories(root_ / "vehicles");
    std::filesystem::create_directories(root_ / "robot_types");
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
  /// Writes `text` as robot_types/<name> and returns its path.
  std::string write_robot_type(const std::string& name, const std::string& text) const {
    const auto p = root_ / "robot_types" / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }
  [[nodiscard]] const std::filesystem::path& root() const { return root_; }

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

/// A vehicle written out in full as config/vehicles/<name>.toml was before
/// robot types (tests/apps/data/<name>_flat.toml), with its URDF relative to
/// a vehicles/ folder beside robots/ again, as in VehicleDir: tests that
/// edit a whole vehicle's text, and the lines they expect, keep working.
inline std::string flat_vehicle_text(const std::string& name) {
  std::string text = read_text("tests/apps/data/" + name + "_flat.toml");
  const std::string from = "\"../../../config/robots/";
  if (const auto at = text.find(from); at != std::string::npos) text.replace(at, from.size(), "\"../robots/");
  return text;
}

}  // namespace tandem::testing
