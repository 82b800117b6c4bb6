tandem_gtest(rt_test SOURCES timespec_test.cpp histogram_test.cpp periodic_clock_test.cpp shm_region_test.cpp
  rt_thread_test.cpp LIBS tandem::rt)
# Two-thread stress of the lock-free structures; also built and run by the tsan preset.
tandem_gtest(rt_lockfree_test SOURCES spsc_ring_test.cpp seqlock_mailbox_test.cpp LIBS tandem::rt
  LABELS "unit;tsan" TIMEOUT 120)
# Links the allocation/lock interposition; only this test binary and tandem-rt do.
tandem_gtest(rt_guard_test SOURCES guard_test.cpp LIBS tandem::rt_guard)
