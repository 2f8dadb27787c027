# hal/can tests. `hal`: the codecs, the frame fuzzer and CanHardware's validation (no CAN needed).
# `hil`: sockets and CanHardware over a real vcan0 (scripts/run-hil-tests.sh runs them, in a VM where
# the kernel has no CAN); they skip with the reason where vcan0 is absent, and fail instead when
# SUREFOOT_REQUIRE_VCAN=1.
if(NOT TARGET surefoot_hal_can)
  return()
endif()

surefoot_add_gtest(hal_can_test
  SOURCES mit_protocol_test.cc imu_protocol_test.cc frame_fuzz_test.cc error_frame_test.cc
          can_hardware_config_test.cc alloc_counter.cc
  DEPS surefoot::hal_can
  LABELS hal)

# Registered by hand rather than with surefoot_add_gtest: every hil test shares vcan0, so they take
# the `vcan` resource lock and never run at the same time, even under ctest -j.
add_executable(hal_can_hil_test
  socket_can_hil_test.cc can_hardware_hil_test.cc fake_motors.cc vcan.cc alloc_counter.cc)
target_link_libraries(hal_can_hil_test PRIVATE surefoot::hal_can GTest::gtest GTest::gtest_main Threads::Threads)
target_include_directories(hal_can_hil_test PRIVATE ${SUREFOOT_SOURCE_ROOT})
surefoot_target_defaults(hal_can_hil_test)
include(GoogleTest)
gtest_discover_tests(hal_can_hil_test
  WORKING_DIRECTORY ${SUREFOOT_SOURCE_ROOT}
  PROPERTIES LABELS hil TIMEOUT 120 RESOURCE_LOCK vcan
  DISCOVERY_TIMEOUT 60)
