# tests/host/: tandem-host-check's library (host/) on captured /proc, /sys and
# /etc trees (data/: rt-host, stock-vm, mixed; data/README.md says where each
# came from), its --fix on a temporary copy of one, the cyclictest parser on
# a captured output, and the app's exit codes. No root, no SCHED_FIFO.
tandem_gtest(host_test SOURCES host_facts_test.cpp verdicts_test.cpp host_fix_test.cpp cyclictest_test.cpp
             LIBS tandem::host TIMEOUT 60)
target_compile_definitions(host_test PRIVATE TANDEM_HOST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
tandem_gtest(host_check_app_test SOURCES host_check_app_test.cpp LIBS tandem::host TIMEOUT 60)
target_compile_definitions(host_check_app_test PRIVATE TANDEM_HOST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                           TANDEM_HOST_CHECK="$<TARGET_FILE:tandem-host-check>")
add_dependencies(host_check_app_test tandem-host-check)
