tandem_gtest(dynamics_test SOURCES skew_test.cpp LIBS tandem::dynamics)
