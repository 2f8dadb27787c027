# systemd: surefootd.service and what installs with it (environment file, CAN bring-up script,
# the surefoot system user, the loopback DDS config the environment file points to).
# `cmake --install build/release [--prefix /usr]` installs them.
set(SUREFOOT_ENV_FILE ${CMAKE_INSTALL_FULL_SYSCONFDIR}/surefoot/surefootd.env)
set(SUREFOOT_CONFIG_DIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/surefoot/config)
set(SUREFOOT_CAN_UP ${CMAKE_INSTALL_FULL_LIBEXECDIR}/surefoot/surefoot-can-up)
set(SUREFOOT_BINDIR ${CMAKE_INSTALL_FULL_BINDIR})
set(SUREFOOT_DDS_CONFIG ${CMAKE_INSTALL_FULL_DATADIR}/surefoot/dds/cyclonedds-loopback.xml)
configure_file(surefootd.service.in surefootd.service @ONLY)
configure_file(surefootd.env.in surefootd.env @ONLY)

# Component "systemd", so that `cmake --install ... --component systemd` installs these alone.
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/surefootd.service DESTINATION lib/systemd/system
        COMPONENT systemd)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/surefootd.env
        DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/surefoot COMPONENT systemd)
install(PROGRAMS surefoot-can-up DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/surefoot
        COMPONENT systemd)
install(FILES surefoot.sysusers.conf DESTINATION lib/sysusers.d RENAME surefoot.conf
        COMPONENT systemd)
install(FILES ${SUREFOOT_SOURCE_ROOT}/config/dds/cyclonedds-loopback.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/surefoot/dds COMPONENT systemd)
