add_executable(tandem-gains main.cpp)
target_link_libraries(tandem-gains PRIVATE tandem::side tandem::vehicle CLI11::CLI11)
