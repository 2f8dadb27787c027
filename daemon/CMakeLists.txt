# daemon: controller assembly, the real-time and lock-step schedulers, wait-free hand-offs, the
# safety supervisor, the shared-memory state segment, sd_notify and its watchdog, signals.

# The state segment's reader library, small enough for any local tool to link.
surefoot_add_library(daemon_shm SOURCES shm_state.cc instance_lock.cc DEPS surefoot::hal surefoot::config)

# The validation of operator commands: pure C++ (no DDS), also what the supervisor receives.
surefoot_add_library(command_validator SOURCES command_validator.cc)

# The daemon's log: a bounded queue and a thread that writes it to stderr (never stalls a caller).
surefoot_add_library(daemon_log SOURCES async_log.cc DEPS Threads::Threads)

surefoot_add_library(daemon
  SOURCES
    daemon.cc
    daemon_config.cc
    lockstep_scheduler.cc
    locomotion.cc
    loop_stats.cc
    notify.cc
    options.cc
    rt_cycle.cc
    rt_scheduler.cc
    rt_thread.cc
    safety_supervisor.cc
    sequencer.cc
    signals.cc
    stand_up_controller.cc
  DEPS surefoot::daemon_shm surefoot::command_validator surefoot::daemon_log surefoot::hal surefoot::config surefoot::model
       surefoot::wbc surefoot::mpc_walk surefoot::probing Threads::Threads
       PkgConfig::SYSTEMD)

# The DDS bridge thread (idl/ is added before daemon/); and its wiring to the rest of the daemon
# (the robot snapshot from the rt loop's state), which only surefootd and the tests need.
surefoot_add_library(dds_bridge
  SOURCES dds_bridge.cc
  DEPS surefoot::dds surefoot::command_validator surefoot::daemon_log Threads::Threads)
surefoot_add_library(daemon_dds
  SOURCES bridge_wiring.cc
  DEPS surefoot::daemon surefoot::dds_bridge)

# surefootd: --hal sim (the default) needs sim/; --hal can is compiled in where hal/can exists.
if(TARGET surefoot_sim)
  add_executable(surefootd surefootd_main.cc)
  target_link_libraries(surefootd PRIVATE surefoot::daemon surefoot::daemon_dds surefoot::config
                                          surefoot::model surefoot::sim)
  if(TARGET surefoot_hal_can)
    target_link_libraries(surefootd PRIVATE surefoot::hal_can)
    target_compile_definitions(surefootd PRIVATE SUREFOOT_HAVE_HAL_CAN=1)
  endif()
  surefoot_target_defaults(surefootd)
  install(TARGETS surefootd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
