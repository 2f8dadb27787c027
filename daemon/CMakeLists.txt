# daemon: controller assembly, the real-time and lock-step schedulers, wait-free hand-offs, the
# safety supervisor, the shared-memory state segment, sd_notify and its watchdog, signals.

# The state segment's reader library, small enough for any local tool to link.
surefoot_add_library(daemon_shm SOURCES shm_state.cc DEPS surefoot::hal surefoot::config)

surefoot_add_library(daemon
  SOURCES
    daemon.cc
    daemon_config.cc
    lockstep_scheduler.cc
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
  DEPS surefoot::daemon_shm surefoot::hal surefoot::config surefoot::wbc Threads::Threads
       PkgConfig::SYSTEMD)

# surefootd: built once a hal backend exists (hal/can; sim/ for --hal sim once it lands).
if(TARGET surefoot_hal_can)
  add_executable(surefootd surefootd_main.cc)
  target_link_libraries(surefootd PRIVATE surefoot::daemon surefoot::config surefoot::hal_can)
  target_compile_definitions(surefootd PRIVATE SUREFOOT_HAVE_HAL_CAN=1)
  surefoot_target_defaults(surefootd)
  install(TARGETS surefootd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
