#pragma once
// The loaders of vehicle and scene files take a path, so their harnesses
// write the input into a private copy of the config/ layout: a temporary
// directory per process with config/robots (the URDFs) and the shipped
// robot-type files linked in, so that `robot_type = "../robot_types/..."`
// and a type's `urdf = "../robots/..."` resolve as they do for the shipped
// vehicles. Removed at exit (left behind if the process crashes).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#ifndef TANDEM_FUZZ_CONFIG_DIR
#error "TANDEM_FUZZ_CONFIG_DIR (the source tree's config/) must be defined by tests/fuzz/CMakeLists.txt"
#endif

namespace tandem::fuzz {

class ConfigSandbox {
 public:
  ConfigSandbox() {
    namespace fs = std::filesystem;
    std::string tmpl = (fs::temp_directory_path() / "tandem-fuzz-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    root_ = tmpl;
    const fs::path shipped = TANDEM_FUZZ_CONFIG_DIR;
    for (const char* sub : {"vehicles", "scenes", "robot_types"}) fs::create_directories(config() / sub);
    fs::create_directory_symlink(shipped / "robots", config() / "robots");
    for (const fs::directory_entry& e : fs::directory_iterator(shipped / "robot_types"))
      fs::create_symlink(e.path(), config() / "robot_types" / e.path().filename());
  }
  ~ConfigSandbox() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  ConfigSandbox(const ConfigSandbox&) = delete;
  ConfigSandbox& operator=(const ConfigSandbox&) = delete;
  ConfigSandbox(ConfigSandbox&&) = delete;
  ConfigSandbox& operator=(ConfigSandbox&&) = delete;

  /// <sandbox>/config: the folder the shipped files' relative paths expect.
  [[nodiscard]] std::filesystem::path config() const { return root_ / "config"; }

  /// Writes `text` to config/<relative> (replacing it) and returns its path.
  [[nodiscard]] std::string write(const std::string& relative, std::string_view text) const {
    const std::filesystem::path p = config() / relative;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) std::abort();
    return p.string();
  }

 private:
  std::filesystem::path root_;
};

/// The process's sandbox, made on first use.
inline const ConfigSandbox& sandbox() {
  static const ConfigSandbox box;
  return box;
}

}  // namespace tandem::fuzz
