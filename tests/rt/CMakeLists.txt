tandem_gtest(rt_test SOURCES timespec_test.cpp LIBS tandem::rt)
