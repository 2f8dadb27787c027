surefoot_add_gtest(yaml_reader_test SOURCES yaml_reader_test.cc DEPS surefoot::config LABELS config)
surefoot_add_gtest(config_loader_test SOURCES config_loader_test.cc DEPS surefoot::config LABELS config)
