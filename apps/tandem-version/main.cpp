// tandem-version: prints the versions of tandem and of every library it was
// built with, so a log from a vehicle says exactly what ran.
#include <lcm/lcm.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdio>

int main() {
  std::printf("tandem %s (%s, -march=native %s)\n", TANDEM_VERSION, TANDEM_BUILD_TYPE,
              TANDEM_NATIVE_FLAG ? "on" : "off");
  std::printf("  compiler  g++ %d.%d.%d\n", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
  std::printf("  Eigen     %d.%d.%d\n", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  // The header's version: tandem-version does not link MuJoCo (only tandem-sim does).
  std::printf("  MuJoCo    %d.%d.%d (headers; linked by tandem-sim only)\n", mjVERSION_HEADER / 100,
              mjVERSION_HEADER / 10 % 10, mjVERSION_HEADER % 10);
  std::printf("  LCM       %d.%d.%d\n", LCM_MAJOR_VERSION, LCM_MINOR_VERSION, LCM_MICRO_VERSION);
  return 0;
}
