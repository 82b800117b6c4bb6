# robot/: the vehicle's controller at run time (WbcController; the loop and
# the CAN path are tested in tests/integration).
tandem_gtest(robot_test SOURCES wbc_gains_test.cpp wbc_faults_test.cpp wbc_telemetry_test.cpp LIBS tandem::robot tandem::vehicle tandem::scene)
