#pragma once
// Owning handles for MuJoCo models and data, loaded with a precise error.
#include <Eigen/Geometry>
#include <memory>
#include <stdexcept>
#include <string>

#include "error/error.hpp"

struct mjModel_;
struct mjData_;

namespace tandem::sim {

/// Thrown when a scene or model file cannot be loaded; the message names the
/// file and MuJoCo's own reason.
class SceneError : public Error {
 public:
  explicit SceneError(const std::string& what) : Error(ErrorKind::kConfig, what) {}
};

struct ModelDeleter {
  void operator()(mjModel_* m) const noexcept;
};
struct DataDeleter {
  void operator()(mjData_* d) const noexcept;
};
using ModelPtr = std::unique_ptr<mjModel_, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData_, DataDeleter>;

/// Loads an MJCF or URDF file. @throws SceneError with file and reason.
[[nodiscard]] ModelPtr load_model(const std::string& path);

/// Loads model text held in memory through MuJoCo's virtual file system (a
/// generated scene is never written to disk); `file`'s extension (.urdf,
/// .xml) chooses MuJoCo's parser. @throws SceneError naming `scene` and
/// MuJoCo's reason.
[[nodiscard]] ModelPtr load_model_text(const std::string& text, const std::string& file,
                                       const std::string& scene);

/// The pose of `body` in the world at the data's last forward pass.
[[nodiscard]] Eigen::Isometry3d body_pose(const mjData_* data, int body);

/// Allocates the data for a model. @throws SceneError on failure.
[[nodiscard]] DataPtr make_data(const mjModel_* model);

/// MuJoCo's version, e.g. "2.2.2".
[[nodiscard]] std::string mujoco_version();

}  // namespace tandem::sim
