# CAN cycle timing on the simulated bus (issue 5): docs/performance.md "CAN bus".
add_executable(bench_can_cycle can_cycle_bench.cpp)
target_link_libraries(bench_can_cycle PRIVATE tandem::flags tandem::drivers)
