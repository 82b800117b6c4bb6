#include "rt/timespec.hpp"

namespace tandem::rt {

timespec from_ns(std::int64_t ns) noexcept {
  std::int64_t sec = ns / kNsPerS;
  std::int64_t rem = ns % kNsPerS;
  if (rem < 0) {  // C++ division truncates toward zero; timespec wants floor.
    rem += kNsPerS;
    sec -= 1;
  }
  timespec t{};
  t.tv_sec = static_cast<time_t>(sec);
  t.tv_nsec = static_cast<long>(rem);
  return t;
}

timespec add_ns(const timespec& t, std::int64_t dt_ns) noexcept {
  return from_ns(to_ns(t) + dt_ns);
}

}  // namespace tandem::rt
