#include "rt/syscall_monitor.hpp"

#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <vector>

namespace tandem::rt {
namespace {

#if defined(__x86_64__)
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_X86_64;
#elif defined(__aarch64__)
constexpr std::uint32_t kAuditArch = AUDIT_ARCH_AARCH64;
#else
#error "SyscallMonitor: unsupported architecture"
#endif

constexpr long kAllow[] = {
    SYS_clock_nanosleep, SYS_clock_gettime, SYS_read,    SYS_write,
    SYS_recvmmsg,        SYS_sendmmsg,      SYS_recvmsg, SYS_sendmsg,
};

sock_filter stmt(std::uint16_t code, std::uint32_t k) {
  return sock_filter{code, 0, 0, k};
}
sock_filter jump(std::uint16_t code, std::uint32_t k, std::uint8_t jt, std::uint8_t jf) {
  return sock_filter{code, jt, jf, k};
}

}  // namespace

std::span<const long> SyscallMonitor::rt_allowlist() noexcept {
  return kAllow;
}

std::uint64_t SyscallMonitor::count(long nr) const noexcept {
  if (nr < 0 || nr >= kMaxSyscallNr) return 0;
  return counts_[static_cast<std::size_t>(nr)].load(std::memory_order_acquire);
}

void SyscallMonitor::start_supervisor() {
  stop_.store(false, std::memory_order_release);
  supervisor_ = std::thread([this] { supervise(); });
}

bool SyscallMonitor::attach_to_this_thread(std::span<const long> allowed, std::string& why_not) noexcept {
  // [arch check] [load nr] [one jeq per allowed nr] [notify] [allow]
  std::vector<sock_filter> prog;
  try {
    prog.reserve(allowed.size() + 6);
  } catch (...) {
    why_not = "out of memory";
    return false;
  }
  const auto n_allowed = static_cast<std::uint8_t>(allowed.size());
  prog.push_back(stmt(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)));
  // Another ABI (not expected): let it through uncounted rather than break it.
  prog.push_back(jump(BPF_JMP | BPF_JEQ | BPF_K, kAuditArch, 0, static_cast<std::uint8_t>(n_allowed + 2)));
  prog.push_back(stmt(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)));
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    const auto to_allow = static_cast<std::uint8_t>(allowed.size() - i);  // skip the rest + notify
    prog.push_back(jump(BPF_JMP | BPF_JEQ | BPF_K, static_cast<std::uint32_t>(allowed[i]), to_allow, 0));
  }
  prog.push_back(stmt(BPF_RET | BPF_K, SECCOMP_RET_USER_NOTIF));
  prog.push_back(stmt(BPF_RET | BPF_K, SECCOMP_RET_ALLOW));
  sock_fprog fprog{static_cast<unsigned short>(prog.size()), prog.data()};

  if (::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) {
    why_not = std::string("prctl(PR_SET_NO_NEW_PRIVS): ") + std::strerror(errno);
    return false;
  }
  const long fd = ::syscall(SYS_seccomp, SECCOMP_SET_MODE_FILTER, SECCOMP_FILTER_FLAG_NEW_LISTENER, &fprog);
  if (fd < 0) {
    why_not = std::string("seccomp(SECCOMP_FILTER_FLAG_NEW_LISTENER): ") + std::strerror(errno);
    return false;
  }
  fd_.store(static_cast<int>(fd), std::memory_order_release);
  return true;
}

void SyscallMonitor::supervise() noexcept {
  while (!stop_.load(std::memory_order_acquire)) {
    const int fd = fd_.load(std::memory_order_acquire);
    if (fd < 0) {
      ::usleep(1000);
      continue;
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) break;  // the monitored thread is gone
    seccomp_notif req{};
    if (::ioctl(fd, SECCOMP_IOCTL_NOTIF_RECV, &req) != 0) continue;  // e.g. the caller was interrupted
    if (req.data.nr >= 0 && req.data.nr < kMaxSyscallNr) {
      counts_[static_cast<std::size_t>(req.data.nr)].fetch_add(1, std::memory_order_relaxed);
    }
    // Counted before the reply, so the monitored thread sees its own call
    // counted as soon as the call returns.
    total_.fetch_add(1, std::memory_order_release);
    seccomp_notif_resp resp{};
    resp.id = req.id;
    resp.flags = SECCOMP_USER_NOTIF_FLAG_CONTINUE;
    (void)::ioctl(fd, SECCOMP_IOCTL_NOTIF_SEND, &resp);
  }
}

void SyscallMonitor::stop() noexcept {
  stop_.store(true, std::memory_order_release);
  if (supervisor_.joinable()) supervisor_.join();
  const int fd = fd_.exchange(-1);
  if (fd >= 0) ::close(fd);
}

}  // namespace tandem::rt
