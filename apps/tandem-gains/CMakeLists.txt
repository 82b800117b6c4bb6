add_executable(tandem-gains main.cpp)
target_link_libraries(tandem-gains PRIVATE tandem::side_common CLI11::CLI11)
