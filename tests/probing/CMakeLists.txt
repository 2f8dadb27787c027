# The probing walk: the state machine on a kinematic rig (unit), its allocation check, the stride
# planner on Ipopt, and the probing walk in the simulator in lock-step (label probing).
if(TARGET surefoot_probing)
  surefoot_add_gtest(probing_machine_test SOURCES probing_machine_test.cc
    DEPS surefoot::probing LABELS probing)
endif()
if(TARGET surefoot_sim_daemon)
  surefoot_add_gtest(probing_sim_test SOURCES probing_sim_test.cc
    DEPS surefoot::sim_daemon LABELS probing sim TIMEOUT 600)
endif()
