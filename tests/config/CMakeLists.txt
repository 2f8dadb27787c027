surefoot_add_gtest(yaml_reader_test SOURCES yaml_reader_test.cc DEPS surefoot::config LABELS config)
