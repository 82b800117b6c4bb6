#include "rt/thread_usage.hpp"

#include <sys/resource.h>

namespace tandem::rt {

ThreadUsage thread_usage() noexcept {
  rusage u{};
  if (::getrusage(RUSAGE_THREAD, &u) != 0) return {};
  return {static_cast<std::uint64_t>(u.ru_minflt), static_cast<std::uint64_t>(u.ru_majflt),
          static_cast<std::uint64_t>(u.ru_nvcsw), static_cast<std::uint64_t>(u.ru_nivcsw)};
}

}  // namespace tandem::rt
