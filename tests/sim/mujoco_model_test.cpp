#include "sim/mujoco_model.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace tandem::sim {
namespace {

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

TEST(MujocoModel, FreeFallMatchesGravity) {
  // A body on a vertical slide joint, no contact: after 1 s of falling its
  // displacement is -g t²/2 up to the integrator's O(dt) error.
  const auto path = write_temp("tandem_fall.xml", R"(
    <mujoco><option timestep="0.0001" gravity="0 0 -9.81" integrator="Euler"/>
      <worldbody><body><joint type="slide" axis="0 0 1"/>
        <geom type="sphere" size="0.1" mass="2" contype="0" conaffinity="0"/></body></worldbody>
    </mujoco>)");
  const ModelPtr m = load_model(path.string());
  const DataPtr d = make_data(m.get());
  for (int i = 0; i < 10000; ++i) mj_step(m.get(), d.get());
  EXPECT_NEAR(d->qpos[0], -0.5 * 9.81, 1e-3);
  EXPECT_NEAR(d->qvel[0], -9.81, 1e-9);
}

TEST(MujocoModel, BadFileNamesFileAndReason) {
  const auto path = write_temp("tandem_bad.xml", "<mujoco><worldbody><body><joint type=\"nope\"/>");
  try {
    (void)load_model(path.string());
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("tandem_bad.xml"), std::string::npos) << e.what();
  }
}

TEST(MujocoModel, VersionIsDebianOne) {
  EXPECT_EQ(mujoco_version().substr(0, 2), "2.");
}

}  // namespace
}  // namespace tandem::sim
