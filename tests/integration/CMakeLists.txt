# Integration tests: controller parts in the simulator (lock-step), daemon + sim, DDS loopback.

# ---- WBC and estimation in the simulator (branch wbc) ----
if(TARGET surefoot_wbc_controller)
  surefoot_add_gtest(wbc_stand_test SOURCES wbc_stand_test.cc
    DEPS surefoot::wbc_controller LABELS wbc sim)
  surefoot_add_gtest(wbc_three_leg_test SOURCES wbc_three_leg_test.cc
    DEPS surefoot::wbc_controller LABELS wbc sim)
  surefoot_add_gtest(wbc_tracking_test SOURCES wbc_tracking_test.cc
    DEPS surefoot::wbc_controller LABELS wbc sim)
  surefoot_add_gtest(wbc_estimation_test SOURCES wbc_estimation_test.cc
    DEPS surefoot::wbc_controller LABELS wbc sim estimation)
endif()
if(TARGET surefoot_wbc_controller AND TARGET surefoot_daemon)
  surefoot_add_gtest(wbc_daemon_test SOURCES wbc_daemon_test.cc
    DEPS surefoot::wbc_controller surefoot::daemon LABELS wbc sim daemon)
endif()
# ---- end wbc ----
