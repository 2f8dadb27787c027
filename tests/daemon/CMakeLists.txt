# daemon tests (label daemon). fake_hardware.cc is a joint-level hal::Hardware test double.
add_library(surefoot_daemon_testing STATIC fake_hardware.cc)
target_link_libraries(surefoot_daemon_testing PUBLIC surefoot::daemon surefoot::config)
target_include_directories(surefoot_daemon_testing PUBLIC ${SUREFOOT_SOURCE_ROOT})
target_compile_definitions(surefoot_daemon_testing PRIVATE SUREFOOT_SOURCE_DIR="${SUREFOOT_SOURCE_ROOT}")
surefoot_target_defaults(surefoot_daemon_testing)

foreach(test wait_free loop_stats rt_thread safety_supervisor rt_cycle lockstep_scheduler
             rt_scheduler notify daemon options sequencer)
  surefoot_add_gtest(daemon_${test}_test SOURCES ${test}_test.cc
    DEPS surefoot_daemon_testing LABELS daemon)
endforeach()

# The state segment, read by a second process.
add_executable(shm_reader_probe shm_reader_probe.cc)
target_link_libraries(shm_reader_probe PRIVATE surefoot::daemon)
target_include_directories(shm_reader_probe PRIVATE ${SUREFOOT_SOURCE_ROOT})
surefoot_target_defaults(shm_reader_probe)
surefoot_add_gtest(daemon_shm_state_test SOURCES shm_state_test.cc DEPS surefoot::daemon
  LABELS daemon)
target_compile_definitions(daemon_shm_state_test PRIVATE
  SHM_READER_PROBE="$<TARGET_FILE:shm_reader_probe>")
add_dependencies(daemon_shm_state_test shm_reader_probe)

# Counts allocations and locks on the rt thread (replaces operator new, interposes malloc and
# the pthread lock functions in this binary only).
surefoot_add_gtest(daemon_rt_alloc_test SOURCES rt_alloc_test.cc
  DEPS surefoot_daemon_testing ${CMAKE_DL_LIBS} LABELS daemon)
if(TARGET surefoot_sim_daemon)  # the walking cycle needs a robot that walks: the ODE one
  target_link_libraries(daemon_rt_alloc_test PRIVATE surefoot::sim_daemon)
  target_compile_definitions(daemon_rt_alloc_test PRIVATE SUREFOOT_WALK_ALLOC_TEST)
endif()

# The next walk is not ended by a solution of the previous one (the ODE robot walks; lock-step
# by hand).
if(TARGET surefoot_sim_daemon)
  surefoot_add_gtest(daemon_walk_restart_test SOURCES walk_restart_test.cc
    DEPS surefoot_daemon_testing surefoot::sim_daemon LABELS daemon sim TIMEOUT 300)
endif()

# The systemd files: installed by `cmake --install`, consistent, the CAN script's behaviour.
add_test(NAME daemon_systemd_install
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/systemd_install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(daemon_systemd_install PROPERTIES LABELS daemon TIMEOUT 60)

# surefootd --hal sim as a process: stands the in-process ODE robot up, sits it down on SIGTERM.
if(TARGET surefootd)
  surefoot_add_gtest(daemon_surefootd_sim_test SOURCES surefootd_sim_test.cc
    DEPS surefoot::daemon surefoot::config LABELS daemon)
  target_compile_definitions(daemon_surefootd_sim_test PRIVATE
    SUREFOOTD="$<TARGET_FILE:surefootd>")
  add_dependencies(daemon_surefootd_sim_test surefootd)
endif()
