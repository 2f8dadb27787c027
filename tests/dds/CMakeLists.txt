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
set_target_properties(dds_test_pki PROPERTIES SUREFOOT_PKI_DIR ${SUREFOOT_TEST_PKI})  # bench_dds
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
# A real surefootd (--hal sim) commanded by the real surefootctl over loopback.
if(TARGET surefootd)
  surefoot_add_gtest(surefootd_dds_test
    SOURCES surefootd_dds_test.cc
    DEPS surefoot::dds surefoot::daemon surefoot::config
    LABELS dds)
  target_compile_definitions(surefootd_dds_test PRIVATE SUREFOOTD="$<TARGET_FILE:surefootd>"
                                                      SUREFOOTCTL="$<TARGET_FILE:surefootctl>")
  add_dependencies(surefootd_dds_test surefootd surefootctl)
  # Labelled daemon as well: gtest_discover_tests takes one label only, so the second is set
  # after the discovered tests are included (on their list, surefootd_dds_test_TESTS).
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/surefootd_dds_test_labels.cmake
       "set_tests_properties(\${surefootd_dds_test_TESTS} PROPERTIES LABELS \"dds;daemon\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_BINARY_DIR}/surefootd_dds_test_labels.cmake)
  # The command path's safety: e-stop under a flood, ordered bursts, fields used or refused,
  # surefootctl's match, one daemon per robot, the state segment.
  surefoot_add_gtest(surefootd_safety_test
    SOURCES surefootd_safety_test.cc
    DEPS surefoot::dds surefoot::daemon
    LABELS dds TIMEOUT 180)
  target_compile_definitions(surefootd_safety_test PRIVATE SUREFOOTD="$<TARGET_FILE:surefootd>"
                                                         SUREFOOTCTL="$<TARGET_FILE:surefootctl>")
  add_dependencies(surefootd_safety_test surefootd surefootctl)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/surefootd_safety_test_labels.cmake
       "set_tests_properties(\${surefootd_safety_test_TESTS} PROPERTIES LABELS \"dds;daemon\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_BINARY_DIR}/surefootd_safety_test_labels.cmake)
  # The same with DDS Security on: the test PKI, the operator, monitor, rogue and no identity.
  surefoot_add_gtest(surefootd_security_test
    SOURCES surefootd_security_test.cc
    DEPS surefoot::dds surefoot::daemon
    LABELS dds)
  target_compile_definitions(surefootd_security_test PRIVATE SUREFOOTD="$<TARGET_FILE:surefootd>"
                                                           SUREFOOTCTL="$<TARGET_FILE:surefootctl>"
                                                           SUREFOOT_TEST_PKI="${SUREFOOT_TEST_PKI}")
  add_dependencies(surefootd_security_test surefootd surefootctl dds_test_pki)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/surefootd_security_test_labels.cmake
       "set_tests_properties(\${surefootd_security_test_TESTS} PROPERTIES LABELS \"dds;daemon\")\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
               ${CMAKE_CURRENT_BINARY_DIR}/surefootd_security_test_labels.cmake)
endif()
