# tandem-host-check: is this host fit for the 1 kHz loop? (docs/host-check.md)
add_executable(tandem-host-check main.cpp)
target_link_libraries(tandem-host-check PRIVATE tandem::flags tandem::host tandem::vehicle CLI11::CLI11)
set_target_properties(tandem-host-check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Installed by deploy/CMakeLists.txt (component runtime), with the other programs.
