#include "rt/rt_thread.hpp"

#include "rt/str_cat.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tandem::rt {
namespace {

std::string os_reason(int err) {
  return std::string(std::strerror(err));
}

// Touches `bytes` of stack so the pages are resident (and locked) before the loop.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  constexpr std::size_t kChunk = 16 * 1024;
  volatile unsigned char buf[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 4096) buf[i] = 0;
  if (bytes > kChunk) prefault_stack(bytes - kChunk);
  buf[0] = buf[0];
}

}  // namespace

std::string RtReport::summary() const {
  std::string s = fifo_set ? str_cat({"SCHED_FIFO ", std::to_string(priority)}) : std::string("SCHED_OTHER");
  s += core >= 0 ? str_cat({" on core ", std::to_string(core)}) : std::string(" (any core)");
  s += affinity_set ? " (pinned)" : " (not pinned)";
  s += memory_locked ? ", memory locked" : ", memory NOT locked";
  s += dma_latency_held ? ", cpu_dma_latency held" : "";
  for (const auto& m : missing) s.append("\n  missing: ").append(m);
  return s;
}

ProcessRt::~ProcessRt() {
  if (dma_fd_ >= 0) ::close(dma_fd_);
}

void ProcessRt::apply(const RtSetup& setup, RtReport& report) {
  if (setup.lock_memory) {
#if defined(__SANITIZE_ADDRESS__)
    // ASan intercepts mlockall as a no-op returning 0 (it would lock the
    // shadow memory): say so instead of reporting memory as locked.
    report.missing.emplace_back("mlockall(MCL_CURRENT|MCL_FUTURE): not available under AddressSanitizer");
#else
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.memory_locked = true;
    } else {
      report.missing.push_back(str_cat({"mlockall(MCL_CURRENT|MCL_FUTURE): ", os_reason(errno),
                                        " (needs CAP_IPC_LOCK or a large RLIMIT_MEMLOCK)"}));
    }
#endif
  }
  // Keep freed memory in the process and never mmap per allocation, so the
  // prefaulted (locked) heap is what later allocations reuse.
  (void)::mallopt(M_TRIM_THRESHOLD, -1);
  (void)::mallopt(M_MMAP_MAX, 0);
  if (setup.heap_prefault_bytes > 0) {
    auto* p = static_cast<volatile unsigned char*>(std::malloc(setup.heap_prefault_bytes));
    if (p != nullptr) {
      for (std::size_t i = 0; i < setup.heap_prefault_bytes; i += 4096) p[i] = 0;
      std::free(const_cast<unsigned char*>(p));
    }
  }
  if (setup.cpu_dma_latency_us >= 0) {
    const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    const std::int32_t us = setup.cpu_dma_latency_us;
    if (fd >= 0 && ::write(fd, &us, sizeof us) == static_cast<ssize_t>(sizeof us)) {
      dma_fd_ = fd;  // the request holds while the fd is open
      report.dma_latency_held = true;
    } else {
      report.missing.push_back(
          str_cat({"/dev/cpu_dma_latency hold at ", std::to_string(us), " us: ", os_reason(errno)}));
      if (fd >= 0) ::close(fd);
    }
  }
}

void configure_current_thread(const RtSetup& setup, RtReport& report) {
  if (setup.core >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (setup.core < CPU_SETSIZE) CPU_SET(static_cast<std::size_t>(setup.core), &set);
    const int rc =
        setup.core < CPU_SETSIZE ? ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set) : EINVAL;
    if (rc == 0) {
      report.affinity_set = true;
    } else {
      report.missing.push_back(
          str_cat({"CPU affinity to core ", std::to_string(setup.core), ": ", os_reason(rc), " (",
                   std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)), " CPUs online)"}));
    }
  }
  if (setup.priority > 0) {
    sched_param sp{};
    sp.sched_priority = setup.priority;
    const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) {
      report.fifo_set = true;
      report.priority = setup.priority;
    } else {
      report.missing.push_back(
          str_cat({"SCHED_FIFO priority ", std::to_string(setup.priority), ": ", os_reason(rc),
                   " (needs CAP_SYS_NICE or RLIMIT_RTPRIO >= ", std::to_string(setup.priority), ")"}));
    }
  }
  prefault_stack(setup.stack_prefault_bytes);
  report.core = ::sched_getcpu();
}

RtThread::~RtThread() {
  join();
}

void RtThread::join() {
  if (thread_.joinable()) thread_.join();
}

RtReport RtThread::start(const RtSetup& setup, Body body, void* ctx) {
  RtReport report;
  process_.apply(setup, report);
  std::atomic<int>& state = state_;
  state.store(0);
  thread_ = std::thread([&setup, &report, &state, body, ctx] {
    configure_current_thread(setup, report);
    state.store(1, std::memory_order_release);
    state.notify_all();
    int s = 1;
    while ((s = state.load(std::memory_order_acquire)) == 1) state.wait(1, std::memory_order_acquire);
    if (s == 2) body(ctx);
  });
  state.wait(0, std::memory_order_acquire);
  RtReport result = report;  // copied before the body may run
  if (!result.complete() && setup.policy == RightsPolicy::kEnforce) {
    state.store(3, std::memory_order_release);
    state.notify_all();
    thread_.join();
    std::string msg = "real-time rights missing (rights policy: enforce):";
    for (const auto& m : result.missing) msg.append("\n  ").append(m);
    throw RightsError(msg);
  }
  if (!result.complete()) {
    std::fprintf(stderr, "WARNING: running WITHOUT full real-time rights (rights policy: best_effort):\n");
    for (const auto& m : result.missing) std::fprintf(stderr, "WARNING:   missing %s\n", m.c_str());
    std::fflush(stderr);
  }
  state.store(2, std::memory_order_release);  // from here the thread touches only state_, body and ctx
  state.notify_all();
  return result;
}

}  // namespace tandem::rt
