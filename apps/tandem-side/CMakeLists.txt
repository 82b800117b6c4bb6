add_executable(tandem-side main.cpp)
target_link_libraries(tandem-side PRIVATE tandem::side tandem::vehicle tandem::rt CLI11::CLI11)
