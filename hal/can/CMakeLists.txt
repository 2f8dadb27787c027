# hal/can: the SocketCAN backend (MIT motor protocol, IMU frames, sockets, CanHardware).
set(_hal_can_deps surefoot::hal)
# config/ is header-only until its loader lands; link its target once it exists.
if(TARGET surefoot::config)
  list(APPEND _hal_can_deps surefoot::config)
endif()
surefoot_add_library(hal_can
  SOURCES mit_protocol.cc imu_protocol.cc socket_can.cc can_hardware.cc
  DEPS ${_hal_can_deps})
