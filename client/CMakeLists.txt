# client: surefootctl, the operator's DDS client of surefootd; `top` reads the daemon's
# shared-memory state segment (and the daemon's names of modes and faults).
surefoot_add_library(client
  SOURCES options.cc surefootctl.cc top.cc
  DEPS surefoot::dds surefoot::daemon_shm surefoot::daemon)

add_executable(surefootctl surefootctl_main.cc)
target_link_libraries(surefootctl PRIVATE surefoot::client)
surefoot_target_defaults(surefootctl)
install(TARGETS surefootctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
