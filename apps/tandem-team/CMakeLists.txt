add_executable(tandem-team main.cpp)
target_link_libraries(tandem-team PRIVATE tandem::side tandem::team tandem::vehicle CLI11::CLI11)
