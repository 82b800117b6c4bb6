// The controller's CAN work of one cycle (receive + decode, encode + send)
// on the simulated bus makes no heap allocation and takes no lock
// (STYLE.md 7, 24), counted by rt/guard.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "rt/guard.hpp"
#include "tests/drivers/can_cycle_fixture.hpp"

namespace tandem::drivers {
namespace {

TEST(CanCycle, NoAllocationNoLockOnTheControllerPath) {
  testing::CanCycleRig rig("alloc-" + std::to_string(getpid()));
  for (int i = 0; i < 20; ++i) (void)rig.cycle(1.0);  // drives reach operation-enabled
  ASSERT_EQ(rig.sim_drive(0).device().state(), Cia402State::kOperationEnabled);
  rt::GuardCounts rt_path{};
  std::size_t frames = 0;
  for (int i = 0; i < 200; ++i) {
    const rt::GuardCounts a = rt::thread_guard_counts();
    rig.controller_sync();
    const rt::GuardCounts b = rt::thread_guard_counts();
    rig.step_time(50'000);
    rig.plant_step();
    rig.step_time(3'000'000);
    const rt::GuardCounts c = rt::thread_guard_counts();
    frames += rig.controller_receive();
    (void)rig.controller_send(2.0);
    const rt::GuardCounts d = rt::thread_guard_counts();
    rig.step_time(1'000'000);
    rig.plant_step();
    const rt::GuardCounts part1 = b - a;
    const rt::GuardCounts part2 = d - c;
    rt_path.allocations += part1.allocations + part2.allocations;
    rt_path.frees += part1.frees + part2.frees;
    rt_path.locks += part1.locks + part2.locks;
  }
  // Default mappings: 2 TPDOs per arm drive, 3 for the base, 2 F/T frames per cycle.
  EXPECT_EQ(frames, 200U * (6 * 2 + 3 + 2));
  EXPECT_EQ(rt_path.allocations, 0U);
  EXPECT_EQ(rt_path.frees, 0U);
  if (rt::locks_counted()) {
    EXPECT_EQ(rt_path.locks, 0U);
  }
  EXPECT_TRUE(rig.drive(0).node().feedback_complete());
  EXPECT_FALSE(rig.ft().sample().stale);
  // The command reached the drive: 2 N m / (gear 1 x rated 1 N m) = 2000 per mille.
  EXPECT_EQ(rig.sim_drive(5).targets()[PdoObject::kTargetTorque], 2000);
}

}  // namespace
}  // namespace tandem::drivers
