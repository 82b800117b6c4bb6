#pragma once
// Takes the real-time rights away from the calling process, so tests running
// as root can check the "missing rights" paths: clears CAP_SYS_NICE and
// CAP_IPC_LOCK (effective, permitted, inheritable, ambient, and from the
// bounding set so an exec cannot regain them), sets RLIMIT_RTPRIO to 0 and
// RLIMIT_MEMLOCK to 64 KiB. Call it in a forked child only.
#include <linux/capability.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace tandem::rt::testing {

/// @return 0 on success, else the errno of the failing call.
inline int drop_rt_rights() {
  for (const int cap : {CAP_SYS_NICE, CAP_IPC_LOCK}) {
    (void)::prctl(PR_CAPBSET_DROP, cap, 0, 0, 0);
  }
  (void)::prctl(PR_CAP_AMBIENT, PR_CAP_AMBIENT_CLEAR_ALL, 0, 0, 0);
  __user_cap_header_struct hdr{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2] = {};
  if (::syscall(SYS_capget, &hdr, data) != 0) return errno;
  const unsigned mask = (1U << CAP_SYS_NICE) | (1U << CAP_IPC_LOCK);  // both < 32
  data[0].effective &= ~mask;
  data[0].permitted &= ~mask;
  data[0].inheritable &= ~mask;
  if (::syscall(SYS_capset, &hdr, data) != 0) return errno;
  const rlimit no_rt{0, 0};
  if (::setrlimit(RLIMIT_RTPRIO, &no_rt) != 0) return errno;
  const rlimit small_lock{64 * 1024, 64 * 1024};
  if (::setrlimit(RLIMIT_MEMLOCK, &small_lock) != 0) return errno;
  return 0;
}

}  // namespace tandem::rt::testing
