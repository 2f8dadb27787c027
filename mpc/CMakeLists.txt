# mpc: the optimal control problem (ocp/) and its solvers (sqp/: the real-time MPC).
surefoot_add_library(mpc_ocp
  SOURCES
    ocp/centroidal_model.cc
    ocp/mode_schedule.cc
    ocp/plan.cc
    ocp/problem.cc
    ocp/swing_trajectory.cc
    ocp/term.cc
    ocp/terms.cc
  DEPS surefoot::model Eigen3::Eigen)

surefoot_add_library(mpc_sqp
  SOURCES
    sqp/centroidal_lq_solver.cc
    sqp/policy.cc
    sqp/sqp_solver.cc
    sqp/worker_pool.cc
  DEPS surefoot::mpc_ocp Threads::Threads)
add_subdirectory(to)
add_subdirectory(walk)
