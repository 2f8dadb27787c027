# client: surefootctl, the operator's DDS client of surefootd.
surefoot_add_library(client
  SOURCES options.cc surefootctl.cc
  DEPS surefoot::dds)

add_executable(surefootctl surefootctl_main.cc)
target_link_libraries(surefootctl PRIVATE surefoot::client)
surefoot_target_defaults(surefootctl)
install(TARGETS surefootctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
