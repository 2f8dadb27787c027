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
# The test PKI, made once at build time (openssl takes seconds; every test case is a process).
set(SUREFOOT_TEST_PKI ${CMAKE_CURRENT_BINARY_DIR}/pki)
add_custom_command(
  OUTPUT ${SUREFOOT_TEST_PKI}/governance.p7s
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${SUREFOOT_TEST_PKI}
  COMMAND ${SUREFOOT_SOURCE_ROOT}/scripts/dds-security-pki.sh --rogue ${SUREFOOT_TEST_PKI} > /dev/null
  DEPENDS ${SUREFOOT_SOURCE_ROOT}/scripts/dds-security-pki.sh
  COMMENT "Making the DDS Security test PKI")
add_custom_target(dds_test_pki DEPENDS ${SUREFOOT_TEST_PKI}/governance.p7s)
surefoot_add_gtest(dds_security_test
  SOURCES dds_security_test.cc
  DEPS surefoot::dds_bridge
  LABELS dds)
target_compile_definitions(dds_security_test PRIVATE SUREFOOT_TEST_PKI="${SUREFOOT_TEST_PKI}"
                                                   SUREFOOTCTL="$<TARGET_FILE:surefootctl>")
add_dependencies(dds_security_test dds_test_pki surefootctl)
surefoot_add_gtest(surefootctl_test
  SOURCES surefootctl_test.cc
  DEPS surefoot::dds_bridge surefoot::daemon
  LABELS dds)
target_compile_definitions(surefootctl_test PRIVATE SUREFOOTCTL="$<TARGET_FILE:surefootctl>")
add_dependencies(surefootctl_test surefootctl)
# The bridge on the daemon's real rt side (needs the daemon's tests' FakeHardware).
if(TARGET surefoot_daemon_testing)
  surefoot_add_gtest(dds_rt_wiring_test
    SOURCES dds_rt_wiring_test.cc
    DEPS surefoot::dds_bridge surefoot_daemon_testing
    LABELS dds)
endif()
