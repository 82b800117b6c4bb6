#include "rt/rt_thread.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <string>

#include "tests/rt/drop_rights.hpp"

namespace tandem::rt {
namespace {

struct ChildResult {
  int exit_code = -1;
  std::string output;  ///< what the child wrote to the pipe
};

/// Runs `fn(out_fd)` in a forked child without RT rights; its return value is the exit code.
template <typename Fn>
ChildResult in_child_without_rights(Fn fn) {
  int p[2];
  if (::pipe(p) != 0) return {};
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(p[0]);
    const int err = testing::drop_rt_rights();
    if (err != 0) {
      dprintf(p[1], "drop_rt_rights failed: errno %d", err);
      ::_exit(90);
    }
    ::_exit(fn(p[1]));
  }
  ::close(p[1]);
  ChildResult r;
  char buf[4096];
  ssize_t n = 0;
  while ((n = ::read(p[0], buf, sizeof buf)) > 0) r.output.append(buf, static_cast<std::size_t>(n));
  ::close(p[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

RtSetup setup_for(RightsPolicy policy) {
  RtSetup s;
  s.core = 0;
  s.priority = 80;
  s.policy = policy;
  s.cpu_dma_latency_us = -1;
  s.heap_prefault_bytes = 1024 * 1024;
  return s;
}

std::atomic<int> g_body_runs{0};
void count_body(void*) {
  g_body_runs.fetch_add(1);
}

TEST(RtThread, EnforceRefusesWithoutRightsAndNamesEachOne) {
  const ChildResult r = in_child_without_rights([](int out) {
    RtThread t;
    try {
      (void)t.start(setup_for(RightsPolicy::kEnforce), count_body, nullptr);
    } catch (const RightsError& e) {
      dprintf(out, "%s", e.what());
      return g_body_runs.load() == 0 ? 0 : 2;
    }
    return 1;
  });
  EXPECT_EQ(r.exit_code, 0) << "0 = RightsError and the body never ran; 1 = no error; 2 = body ran\n"
                            << r.output;
  EXPECT_NE(r.output.find("real-time rights missing (rights policy: enforce):"), std::string::npos)
      << r.output;
  EXPECT_NE(
      r.output.find(
          "SCHED_FIFO priority 80: Operation not permitted (needs CAP_SYS_NICE or RLIMIT_RTPRIO >= 80)"),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("mlockall(MCL_CURRENT|MCL_FUTURE): "), std::string::npos) << r.output;
}

TEST(RtThread, BestEffortWarnsRunsAndReportsWhatItGot) {
  const ChildResult r = in_child_without_rights([](int out) {
    RtThread t;
    RtReport rep;
    try {
      rep = t.start(setup_for(RightsPolicy::kBestEffort), count_body, nullptr);
    } catch (const std::exception& e) {
      dprintf(out, "threw: %s", e.what());
      return 1;
    }
    t.join();
    dprintf(out, "%s", rep.summary().c_str());
    if (g_body_runs.load() != 1) return 2;
    if (rep.fifo_set || rep.memory_locked || !rep.affinity_set || rep.core != 0) return 3;
    return rep.missing.size() == 2 ? 0 : 4;
  });
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("SCHED_OTHER on core 0 (pinned), memory NOT locked"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("missing: SCHED_FIFO priority 80"), std::string::npos) << r.output;
}

TEST(RtThread, ReportMatchesWhatTheThreadRunsWith) {
  // Whatever this machine grants (root or not), the report must be true.
  struct Seen {
    int policy = -1;
    int priority = -1;
  } seen;
  RtSetup s = setup_for(RightsPolicy::kBestEffort);
  s.lock_memory = false;  // do not lock the whole test binary
  RtThread t;
  const RtReport rep = t.start(
      s,
      [](void* ctx) {
        auto* out = static_cast<Seen*>(ctx);
        sched_param sp{};
        (void)::pthread_getschedparam(::pthread_self(), &out->policy, &sp);
        out->priority = sp.sched_priority;
      },
      &seen);
  t.join();
  EXPECT_EQ(rep.fifo_set, seen.policy == SCHED_FIFO);
  EXPECT_EQ(rep.priority, rep.fifo_set ? seen.priority : 0);
  EXPECT_EQ(rep.complete(), rep.missing.empty());
}

TEST(RtThread, NonexistentCoreIsReported) {
  RtSetup s = setup_for(RightsPolicy::kEnforce);
  s.core = 1000;
  s.priority = 0;
  s.lock_memory = false;
  RtThread t;
  try {
    (void)t.start(s, count_body, nullptr);
    FAIL() << "core 1000 cannot exist here";
  } catch (const RightsError& e) {
    EXPECT_NE(std::string(e.what()).find("CPU affinity to core 1000: Invalid argument"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tandem::rt
