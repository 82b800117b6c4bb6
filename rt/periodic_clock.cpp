#include "rt/periodic_clock.hpp"

#include <cerrno>
#include <ctime>

#include "rt/timespec.hpp"

namespace tandem::rt {

NextDeadline next_deadline(std::int64_t prev_deadline_ns, std::int64_t now_ns,
                           std::int64_t period_ns) noexcept {
  const std::int64_t on_time = prev_deadline_ns + period_ns;
  if (now_ns < on_time) return {on_time, 0};
  const std::int64_t k = (now_ns - on_time) / period_ns + 1;
  return {on_time + k * period_ns, static_cast<std::uint32_t>(k)};
}

std::int64_t monotonic_ns() noexcept {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

std::int64_t realtime_ns() noexcept {
  timespec t{};
  ::clock_gettime(CLOCK_REALTIME, &t);
  return to_ns(t);
}

void PeriodicClock::start() noexcept {
  deadline_ns_ = monotonic_ns();  // wait() adds the first period
  origin_ns_ = deadline_ns_;
  cycle_ = 0;
}

void PeriodicClock::start_aligned(std::int64_t grid_offset_ns) noexcept {
  const std::int64_t now = monotonic_ns();
  std::int64_t phase = (now + grid_offset_ns) % period_ns_;
  if (phase < 0) phase += period_ns_;
  deadline_ns_ = now - phase;  // a grid point at or before now: wait() adds the first period
  // A first deadline a few µs away would count as an overrun before cycle 0.
  if (period_ns_ - phase < 50'000) deadline_ns_ += period_ns_;
  origin_ns_ = deadline_ns_;
  cycle_ = 0;
}

Tick PeriodicClock::wait() noexcept {
  const NextDeadline next = next_deadline(deadline_ns_, monotonic_ns(), period_ns_);
  Tick t;
  t.skipped = next.skipped;
  t.overrun = next.skipped != 0;
  counter_.account(next.skipped);
  deadline_ns_ = next.deadline_ns;
  const timespec ts = from_ns(deadline_ns_);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  t.wake_ns = monotonic_ns();
  t.deadline_ns = deadline_ns_;
  t.latency_ns = t.wake_ns - deadline_ns_;
  t.cycle = cycle_++;
  return t;
}

}  // namespace tandem::rt
