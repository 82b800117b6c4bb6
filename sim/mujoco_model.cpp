#include "sim/mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <array>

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
