# bench/lcm-side: tandem-side CPU use at 1 kHz and LCM latency (issue 6).
add_executable(lcm_side_latency lcm_side_latency.cpp)
target_link_libraries(lcm_side_latency PRIVATE tandem::flags tandem::side CLI11::CLI11)
