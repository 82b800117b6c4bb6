#include "sim/mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <array>
#include <cstring>
#include <memory>

namespace tandem::sim {

void ModelDeleter::operator()(mjModel_* m) const noexcept {
  mj_deleteModel(m);
}
void DataDeleter::operator()(mjData_* d) const noexcept {
  mj_deleteData(d);
}

ModelPtr load_model(const std::string& path) {
  std::array<char, 1024> error{};
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  if (m == nullptr) {
    throw SceneError(path + ": MuJoCo could not load the model: " + std::string(error.data()));
  }
  return ModelPtr(m);
}

ModelPtr load_model_text(const std::string& text, const std::string& file, const std::string& scene) {
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: never on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(text.size())) != 0)
    throw SceneError("scene '" + scene + "': MuJoCo VFS refused the scene");
  const int i = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[i], text.data(), text.size());
  std::array<char, 1024> error{};
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw SceneError("scene '" + scene + "': MuJoCo could not load it: " + error.data());
  return ModelPtr(m);
}

Eigen::Isometry3d body_pose(const mjData_* data, int body) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double* R = data->xmat + 9 * body;
  T.linear() << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
  T.translation() << data->xpos[3 * body], data->xpos[3 * body + 1], data->xpos[3 * body + 2];
  return T;
}

DataPtr make_data(const mjModel_* model) {
  mjData* d = mj_makeData(model);
  if (d == nullptr) throw SceneError("MuJoCo could not allocate mjData");
  return DataPtr(d);
}

std::string mujoco_version() {
  const int v = mj_version();  // e.g. 222 for 2.2.2
  return std::to_string(v / 100) + "." + std::to_string((v / 10) % 10) + "." + std::to_string(v % 10);
}

}  // namespace tandem::sim
