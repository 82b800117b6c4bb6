# tests/team/: team files (issue 15): loading, refusals, the object's trajectory.
tandem_gtest(team_file_test SOURCES team_file_test.cpp LIBS tandem::team)
target_compile_options(team_file_test PRIVATE -Wno-restrict)
