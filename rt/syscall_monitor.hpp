#pragma once
// Counts the system calls one thread makes, for the RT-section guard
// (STYLE.md 7: no syscalls in the cycle but the sleep and the CAN I/O).
// A seccomp filter installed on the monitored thread lets an allowlist of
// calls through untouched and reports every other call to a supervisor
// thread (SECCOMP_RET_USER_NOTIF), which counts it by number and lets it
// continue unchanged (SECCOMP_USER_NOTIF_FLAG_CONTINUE, Linux >= 5.5).
// Diagnostic mode only (tandem-rt --check-rt): a reported call costs a round
// trip to the supervisor. A filter cannot be removed; it ends with the thread.
#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <thread>

namespace tandem::rt {

class SyscallMonitor {
 public:
  static constexpr int kMaxSyscallNr = 512;

  SyscallMonitor() = default;
  SyscallMonitor(const SyscallMonitor&) = delete;
  SyscallMonitor& operator=(const SyscallMonitor&) = delete;
  SyscallMonitor(SyscallMonitor&&) = delete;
  SyscallMonitor& operator=(SyscallMonitor&&) = delete;
  ~SyscallMonitor() { stop(); }

  /// Starts the supervisor thread (call from a non-RT thread, before the
  /// monitored thread attaches, so the supervisor does not inherit its
  /// SCHED_FIFO priority and core).
  void start_supervisor();

  /// Installs the filter on the CALLING thread: numbers in `allowed` pass,
  /// every other call is counted. Call before the RT section. Returns false
  /// and sets `why_not` when the kernel refuses (no seccomp, no user
  /// notification); nothing is counted then.
  bool attach_to_this_thread(std::span<const long> allowed, std::string& why_not) noexcept;

  /// Stops and joins the supervisor. Idempotent.
  void stop() noexcept;

  /// Calls counted so far (all numbers). RT-safe.
  [[nodiscard]] std::uint64_t total() const noexcept { return total_.load(std::memory_order_acquire); }
  /// Calls counted for one syscall number (out of range: 0). RT-safe.
  [[nodiscard]] std::uint64_t count(long nr) const noexcept;
  [[nodiscard]] bool attached() const noexcept { return fd_.load(std::memory_order_acquire) >= 0; }

  /// The calls the RT loop may make: clock_nanosleep and clock_gettime
  /// (normally the vDSO), and the CAN socket I/O (read, write, recvmmsg,
  /// sendmmsg, recvmsg, sendmsg).
  [[nodiscard]] static std::span<const long> rt_allowlist() noexcept;

 private:
  void supervise() noexcept;
  std::atomic<int> fd_{-1};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> total_{0};
  std::array<std::atomic<std::uint64_t>, kMaxSyscallNr> counts_{};
  std::thread supervisor_;
};

}  // namespace tandem::rt
