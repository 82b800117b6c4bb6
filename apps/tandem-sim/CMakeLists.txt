add_executable(tandem-sim main.cpp team_run.cpp)
target_link_libraries(tandem-sim PRIVATE tandem::sim_team tandem::sim_vehicle tandem::vehicle tandem::scene tandem::sim
  tandem::team tandem::drivers tandem::rt tandem::control CLI11::CLI11 nlohmann_json::nlohmann_json)
