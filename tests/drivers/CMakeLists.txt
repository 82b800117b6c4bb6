tandem_gtest(drivers_test
  SOURCES frame_test.cpp bit_timing_test.cpp sim_bus_test.cpp sim_fault_test.cpp
  LIBS tandem::drivers)
