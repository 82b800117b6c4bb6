tandem_gtest(msgs_test SOURCES lcm_roundtrip_test.cpp LIBS tandem::msgs)
