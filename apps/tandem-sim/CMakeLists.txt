add_executable(tandem-sim main.cpp sim_vehicle.cpp)
target_link_libraries(tandem-sim PRIVATE tandem::apps_common tandem::apps_scene tandem::sim tandem::drivers
  tandem::rt tandem::control CLI11::CLI11 nlohmann_json::nlohmann_json)
