tandem_gtest(apps_test SOURCES parse_test.cpp config_error_test.cpp LIBS tandem::apps_common)
