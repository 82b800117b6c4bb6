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

namespace tandem::apps {
namespace {

TEST(ExitCode, EachErrorClassMapsByItsKind) {
  EXPECT_EQ(rt_exit::exit_code(ConfigError("romeo.toml:3: rt.priority: out of range")), rt_exit::kConfig);
  EXPECT_EQ(rt_exit::exit_code(dynamics::ModelError("arm.urdf: joint j7: no axis")), rt_exit::kConfig);
  EXPECT_EQ(rt_exit::exit_code(UsageError("--gains: 3 values, expected 13")), rt_exit::kUsage);
  EXPECT_EQ(rt_exit::exit_code(rt::RightsError("SCHED_FIFO refused")), rt_exit::kRights);
  EXPECT_EQ(rt_exit::exit_code(rt::ShmError(rt::ShmErrorKind::kInUse, "/tandem-romeo-telemetry")),
            rt_exit::kShm);
  EXPECT_EQ(rt_exit::exit_code(IoError("bus arm_a: no such device")), rt_exit::kIo);
}

TEST(ExitCode, ForeignExceptionsAreInternalErrors) {
  EXPECT_EQ(rt_exit::exit_code(std::runtime_error("?")), rt_exit::kError);
  EXPECT_EQ(rt_exit::exit_code(std::bad_alloc()), rt_exit::kError);
}

TEST(ExitCode, CodesAreDistinct) {
  const int codes[] = {rt_exit::kOk,     rt_exit::kError, rt_exit::kUsage,         rt_exit::kConfig,
                       rt_exit::kRights, rt_exit::kShm,   rt_exit::kCheckRtFailed, rt_exit::kFault,
                       rt_exit::kIo};
  for (std::size_t i = 0; i < std::size(codes); ++i)
    for (std::size_t j = i + 1; j < std::size(codes); ++j) EXPECT_NE(codes[i], codes[j]);
}

}  // namespace
}  // namespace tandem::apps
