# Tests of sim/ (LABELS sim).
surefoot_add_gtest(sim_robot_test SOURCES robot_sim_test.cc DEPS surefoot::sim LABELS sim)
