#pragma once
// Real-time thread setup (STYLE.md 11): mlockall, heap/stack prefault,
// optional /dev/cpu_dma_latency hold, CPU affinity and SCHED_FIFO. Whether a
// missing right is fatal is an explicit policy; either way the report says
// what the thread actually got.
//
// Configuration time only (throws, allocates); the body it runs is the RT part.
#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "error/error.hpp"

namespace tandem::rt {

enum class RightsPolicy {
  kEnforce,     ///< any missing right: RightsError, the body never runs (default on a vehicle)
  kBestEffort,  ///< missing rights: loud warning, run anyway (tests, development)
};

struct RtSetup {
  int core = -1;     ///< CPU to pin to; -1 = leave affinity alone
  int priority = 0;  ///< SCHED_FIFO priority 1..99; 0 = stay SCHED_OTHER
  RightsPolicy policy = RightsPolicy::kEnforce;
  int cpu_dma_latency_us = -1;  ///< -1 = do not hold /dev/cpu_dma_latency
  bool lock_memory = true;      ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t stack_prefault_bytes = 256 * 1024;
  std::size_t heap_prefault_bytes = 8 * 1024 * 1024;
};

/// What the process and the thread actually got.
struct RtReport {
  bool memory_locked = false;
  bool dma_latency_held = false;
  bool affinity_set = false;
  bool fifo_set = false;
  int core = -1;                     ///< CPU the thread runs on after setup
  int priority = 0;                  ///< SCHED_FIFO priority obtained (0 = SCHED_OTHER)
  std::vector<std::string> missing;  ///< one line per right not obtained, with the OS reason

  [[nodiscard]] bool complete() const noexcept { return missing.empty(); }
  /// "SCHED_FIFO 80 on core 1, memory locked, dma latency held" (+ missing).
  [[nodiscard]] std::string summary() const;
};

/// Thrown by RtThread::start() under kEnforce; what() names every missing right.
class RightsError : public Error {
 public:
  explicit RightsError(const std::string& what) : Error(ErrorKind::kRights, what) {}
};

/// Process-wide part (main thread): mlockall, malloc tuning + heap prefault,
/// dma latency hold. Records results and problems into `report`.
class ProcessRt {
 public:
  ProcessRt() = default;
  ProcessRt(const ProcessRt&) = delete;
  ProcessRt& operator=(const ProcessRt&) = delete;
  ~ProcessRt();
  void apply(const RtSetup& setup, RtReport& report);

 private:
  int dma_fd_ = -1;
};

/// Thread part, applied by the calling thread to itself: affinity, SCHED_FIFO,
/// stack prefault. Records results and problems into `report`.
void configure_current_thread(const RtSetup& setup, RtReport& report);

/// One RT thread. start() sets up the process, spawns the thread, lets it set
/// itself up, applies the policy and only then lets `body(ctx)` run.
class RtThread {
 public:
  using Body = void (*)(void* ctx);

  RtThread() = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  ~RtThread();

  /// @throws RightsError under kEnforce if anything is missing (the thread
  /// has been joined and `body` never ran); std::system_error if the thread
  /// cannot be created. Under kBestEffort prints the missing rights to
  /// stderr as a warning and runs `body`.
  RtReport start(const RtSetup& setup, Body body, void* ctx);
  void join();

 private:
  ProcessRt process_;
  std::atomic<int> state_{0};  ///< 0 setting up, 1 set up, 2 run body, 3 do not run
  std::thread thread_;
};

}  // namespace tandem::rt
