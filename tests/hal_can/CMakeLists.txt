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
