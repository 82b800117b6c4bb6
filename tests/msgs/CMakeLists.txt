tandem_gtest(msgs_test SOURCES lcm_roundtrip_test.cpp LIBS tandem::msgs tandem::gains)
tandem_gtest(gains_test SOURCES gains_check_test.cpp gains_gate_test.cpp LIBS tandem::gains_lcm)
