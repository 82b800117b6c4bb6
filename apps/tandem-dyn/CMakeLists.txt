# tandem-dyn: evaluate the dynamics model at one state, print JSON (issue 3).
add_executable(tandem-dyn main.cpp json_out.cpp)
target_link_libraries(tandem-dyn PRIVATE tandem::schema tandem::dynamics_urdf CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(tandem-dyn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
