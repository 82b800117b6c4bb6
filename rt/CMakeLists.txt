# rt/: the real-time executive. Depends on libc/pthread only (DESIGN.md).
tandem_library(rt
  SOURCES timespec.cpp periodic_clock.cpp histogram.cpp phase_stats.cpp shm_region.cpp rt_thread.cpp
          thread_usage.cpp syscall_monitor.cpp instance_lock.cpp
  DEPS tandem::error Threads::Threads)

# Allocation/lock interposition: replaces malloc & co. in every executable that
# links it, so only tandem-rt and the guard tests do.
tandem_library(rt_guard
  SOURCES guard.cpp
  DEPS tandem::rt ${CMAKE_DL_LIBS})
