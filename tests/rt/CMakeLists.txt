tandem_gtest(rt_test SOURCES timespec_test.cpp histogram_test.cpp periodic_clock_test.cpp shm_region_test.cpp
  rt_thread_test.cpp thread_usage_test.cpp syscall_monitor_test.cpp LIBS tandem::rt)
# Two-thread stress of the lock-free structures; also built and run by the tsan preset.
tandem_gtest(rt_lockfree_test SOURCES spsc_ring_test.cpp seqlock_mailbox_test.cpp LIBS tandem::rt
  LABELS "unit;tsan" TIMEOUT 120)
# Links the allocation/lock interposition; only this test binary and tandem-rt do.
tandem_gtest(rt_guard_test SOURCES guard_test.cpp LIBS tandem::rt_guard)

# tandem-rt's loop and process tests. Their sources are in tests/integration/
# (STYLE.md 23); they are declared here, next to the rt tests, so the shared
# tests/integration/CMakeLists.txt needs no edit.
if(TARGET tandem-rt)
  tandem_gtest(rt_loop_test
    SOURCES ${PROJECT_SOURCE_DIR}/tests/integration/rt_loop_test.cpp
    LIBS tandem::robot_loop tandem::rt_guard LABELS integration TIMEOUT 60)
  target_compile_definitions(rt_loop_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TANDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  tandem_gtest(rt_process_test SOURCES ${PROJECT_SOURCE_DIR}/tests/integration/rt_process_test.cpp
    LIBS tandem::robot tandem::vehicle tandem::rt nlohmann_json::nlohmann_json LABELS timing TIMEOUT 120)
  target_compile_definitions(rt_process_test PRIVATE TANDEM_RT_BIN="$<TARGET_FILE:tandem-rt>"
    TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TANDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_compile_options(rt_process_test PRIVATE -Wno-restrict)  # GCC bug 105329, see tests/apps
  add_dependencies(rt_process_test tandem-rt)
endif()
