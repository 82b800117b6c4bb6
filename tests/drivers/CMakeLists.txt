tandem_gtest(drivers_test SOURCES frame_test.cpp LIBS tandem::drivers)
