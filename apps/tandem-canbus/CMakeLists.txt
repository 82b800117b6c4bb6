add_executable(tandem-canbus main.cpp commands.cpp)
target_link_libraries(tandem-canbus PRIVATE tandem::flags tandem::vehicle tandem::drivers CLI11::CLI11)
