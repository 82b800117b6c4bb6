// One error hierarchy, one exit code per kind: every error class a library
// throws says its kind, and tandem-rt maps kinds (not catch clauses) to
// its documented exit codes.
#include <gtest/gtest.h>

#include <iterator>
#include <new>
#include <stdexcept>

#include "apps/tandem-rt/exit_codes.hpp"
#include "dynamics/model.hpp"
#include "rt/rt_thread.hpp"
#include "rt/shm_region.hpp"
#include "schema/config_error.hpp"
#include "schema/parse.hpp"

namespace tandem {
namespace {

TEST(ExitCode, EachErrorClassMapsByItsKind) {
  EXPECT_EQ(apps::rt_exit::exit_code(schema::ConfigError("romeo.toml:3: rt.priority: out of range")),
            apps::rt_exit::kConfig);
  EXPECT_EQ(apps::rt_exit::exit_code(dynamics::ModelError("arm.urdf: joint j7: no axis")),
            apps::rt_exit::kConfig);
  EXPECT_EQ(apps::rt_exit::exit_code(schema::UsageError("--gains: 3 values, expected 13")),
            apps::rt_exit::kUsage);
  EXPECT_EQ(apps::rt_exit::exit_code(rt::RightsError("SCHED_FIFO refused")), apps::rt_exit::kRights);
  EXPECT_EQ(apps::rt_exit::exit_code(rt::ShmError(rt::ShmErrorKind::kInUse, "/tandem-romeo-telemetry")),
            apps::rt_exit::kShm);
  EXPECT_EQ(apps::rt_exit::exit_code(IoError("bus arm_a: no such device")), apps::rt_exit::kIo);
}

TEST(ExitCode, ForeignExceptionsAreInternalErrors) {
  EXPECT_EQ(apps::rt_exit::exit_code(std::runtime_error("?")), apps::rt_exit::kError);
  EXPECT_EQ(apps::rt_exit::exit_code(std::bad_alloc()), apps::rt_exit::kError);
}

TEST(ExitCode, CodesAreDistinct) {
  const int codes[] = {
      apps::rt_exit::kOk,     apps::rt_exit::kError, apps::rt_exit::kUsage,         apps::rt_exit::kConfig,
      apps::rt_exit::kRights, apps::rt_exit::kShm,   apps::rt_exit::kCheckRtFailed, apps::rt_exit::kFault,
      apps::rt_exit::kIo};
  for (std::size_t i = 0; i < std::size(codes); ++i)
    for (std::size_t j = i + 1; j < std::size(codes); ++j) EXPECT_NE(codes[i], codes[j]);
}

}  // namespace
}  // namespace tandem
