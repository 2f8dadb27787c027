# The crawl: CrawlWalker and the policy reference (unit), their allocation check, and the MPC +
# WBC walking in the simulator in lock-step (label walk).
if(TARGET surefoot_wbc AND TARGET surefoot_mpc_walk)
  surefoot_add_gtest(crawl_walker_test SOURCES crawl_walker_test.cc
    DEPS surefoot::wbc surefoot::mpc_walk surefoot::config LABELS walk mpc)

  # No allocation: the model, MPC and reference sources compiled here with Eigen's malloc check
  # (an assertion, hence -UNDEBUG), the library builds being without it.
  set(_walk_rt_sources
      ${SUREFOOT_SOURCE_ROOT}/model/robot_model.cc ${SUREFOOT_SOURCE_ROOT}/model/algorithms.cc
      ${SUREFOOT_SOURCE_ROOT}/model/support_polygon.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/ocp/centroidal_model.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/ocp/mode_schedule.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/ocp/plan.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/ocp/problem.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/ocp/swing_trajectory.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/ocp/term.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/ocp/terms.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/sqp/centroidal_lq_solver.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/sqp/policy.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/sqp/sqp_solver.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/sqp/worker_pool.cc
      ${SUREFOOT_SOURCE_ROOT}/mpc/walk/crawl_walker.cc
      ${SUREFOOT_SOURCE_ROOT}/wbc/policy_reference.cc)
  surefoot_add_gtest(walk_no_alloc_test SOURCES walk_no_alloc_test.cc ${_walk_rt_sources}
    DEPS surefoot::config Eigen3::Eigen urdfdom::urdfdom_model Threads::Threads LABELS walk)
  target_compile_definitions(walk_no_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(walk_no_alloc_test PRIVATE -UNDEBUG)
endif()
if(TARGET surefoot_sim_daemon AND TARGET surefoot_mpc_walk)
  surefoot_add_gtest(walk_sim_test SOURCES walk_sim_test.cc
    DEPS surefoot::sim_daemon surefoot::mpc_walk LABELS walk sim TIMEOUT 300)
endif()
