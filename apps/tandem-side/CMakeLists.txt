add_executable(tandem-side main.cpp side_core.cpp shm_rt_link.cpp)
target_link_libraries(tandem-side PRIVATE tandem::side_common tandem::rt CLI11::CLI11)
