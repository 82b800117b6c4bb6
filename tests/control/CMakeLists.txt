tandem_gtest(control_test SOURCES gain_design_test.cpp LIBS tandem::control)
