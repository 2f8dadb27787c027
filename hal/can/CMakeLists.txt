# hal/can: the SocketCAN backend (MIT motor protocol, IMU frames, sockets, CanHardware).
surefoot_add_library(hal_can
  SOURCES mit_protocol.cc imu_protocol.cc socket_can.cc can_hardware.cc
  DEPS surefoot::hal surefoot::config)
