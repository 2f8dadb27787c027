# DDS interface tests (label dds): the command validator, IDL round trips and QoS over real
# participants on loopback, DDS Security with a generated PKI, the bridge and surefootctl.
# Every test process uses the project's loopback configuration (dds_test_env.h), also under a
# bare `ctest`.
surefoot_add_gtest(command_validator_test
  SOURCES command_validator_test.cc
  DEPS surefoot::command_validator GTest::gmock
  LABELS dds)
surefoot_add_gtest(dds_roundtrip_test
  SOURCES dds_roundtrip_test.cc
  DEPS surefoot::dds
  LABELS dds)
surefoot_add_gtest(dds_qos_test
  SOURCES dds_qos_test.cc
  DEPS surefoot::dds
  LABELS dds)
surefoot_add_gtest(dds_bridge_test
  SOURCES dds_bridge_test.cc
  DEPS surefoot::dds_bridge
  LABELS dds)
