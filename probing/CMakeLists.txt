# probing: the stepping-probing state machine (paper Sec. II-D), its rendering into the MPC's plan
# (ProbingWalker) and the stride TO's request and response (StridePlanner, on the planner thread).
surefoot_add_library(probing
  SOURCES
    probing_machine.cc
    probing_walker.cc
    stride_planner.cc
  DEPS surefoot::mpc_walk surefoot::mpc_to surefoot::mpc_sqp surefoot::wbc surefoot::estimation
       surefoot::config)
