# The crawl: CrawlWalker and the policy reference (unit), and the MPC + WBC walking in the
# simulator in lock-step (label walk).
if(TARGET surefoot_wbc_controller AND TARGET surefoot_mpc_walk)
  surefoot_add_gtest(walk_sim_test SOURCES walk_sim_test.cc
    DEPS surefoot::wbc_controller surefoot::mpc_walk LABELS walk sim TIMEOUT 300)
endif()
