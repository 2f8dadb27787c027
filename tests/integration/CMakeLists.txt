# Integration tests. `hil`: surefootd --hal can against surefoot-sim emulate over vcan0..vcan3
# (scripts/run-hil-tests.sh runs them, in a VM where the kernel has no CAN). Like every hil test
# they take the `vcan` resource lock, and skip with the reason (or fail, with
# SUREFOOT_REQUIRE_VCAN=1) where vcan is absent, through tests/hal_can/vcan.h.
if(TARGET surefootd AND TARGET surefoot_sim_main AND TARGET surefoot_vcan_testing)
  add_executable(surefootd_hil_test surefootd_hil_test.cc)
  target_link_libraries(surefootd_hil_test PRIVATE surefoot::daemon surefoot::hal_can
    surefoot_vcan_testing GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(surefootd_hil_test PRIVATE ${SUREFOOT_SOURCE_ROOT})
  target_compile_definitions(surefootd_hil_test PRIVATE
    SUREFOOTD="$<TARGET_FILE:surefootd>" SUREFOOT_SIM="$<TARGET_FILE:surefoot_sim_main>")
  add_dependencies(surefootd_hil_test surefootd surefoot_sim_main)
  surefoot_target_defaults(surefootd_hil_test)
  include(GoogleTest)
  gtest_discover_tests(surefootd_hil_test
    WORKING_DIRECTORY ${SUREFOOT_SOURCE_ROOT}
    PROPERTIES LABELS hil TIMEOUT 300 RESOURCE_LOCK vcan
    DISCOVERY_TIMEOUT 60)
endif()

# Controller parts in the simulator (lock-step), daemon + sim.

# ---- WBC and estimation in the simulator (branch wbc) ----
if(TARGET surefoot_sim_daemon)
  surefoot_add_gtest(wbc_stand_test SOURCES wbc_stand_test.cc
    DEPS surefoot::sim_daemon LABELS wbc sim)
  surefoot_add_gtest(wbc_three_leg_test SOURCES wbc_three_leg_test.cc
    DEPS surefoot::sim_daemon LABELS wbc sim)
  surefoot_add_gtest(wbc_tracking_test SOURCES wbc_tracking_test.cc
    DEPS surefoot::sim_daemon LABELS wbc sim)
  surefoot_add_gtest(wbc_estimation_test SOURCES wbc_estimation_test.cc
    DEPS surefoot::sim_daemon LABELS wbc sim estimation)
endif()
if(TARGET surefoot_sim_daemon)
  surefoot_add_gtest(wbc_daemon_test SOURCES wbc_daemon_test.cc
    DEPS surefoot::sim_daemon LABELS wbc sim daemon)
endif()
# ---- end wbc ----

# ---- walking: the daemon's parts (RtCycle + Locomotion + Sequencer) in lock-step ----
if(TARGET surefoot_sim_daemon)
  surefoot_add_gtest(walk_daemon_test SOURCES walk_daemon_test.cc
    DEPS surefoot::sim_daemon LABELS walk daemon sim TIMEOUT 600)
endif()
