if(TARGET surefoot_wbc)
  # The solver against Ipopt (an independent interior-point method) and closed forms.
  surefoot_add_gtest(dense_qp_solver_test
    SOURCES dense_qp_solver_test.cc ipopt_qp.cc
    DEPS surefoot::wbc PkgConfig::IPOPT
    LABELS wbc)

  # No allocation in Solve: this binary compiles the solver's source itself with Eigen's malloc
  # check (an assertion, hence -UNDEBUG) instead of linking the library built without it.
  surefoot_add_gtest(dense_qp_solver_no_alloc_test
    SOURCES dense_qp_solver_no_alloc_test.cc ${SUREFOOT_SOURCE_ROOT}/wbc/qp/dense_qp_solver.cc
    DEPS Eigen3::Eigen
    LABELS wbc)
  target_compile_definitions(dense_qp_solver_no_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(dense_qp_solver_no_alloc_test PRIVATE -UNDEBUG)
endif()

# ---- WBC, balance modes, support triangle (branch wbc) ----
if(TARGET surefoot_wbc)
  surefoot_add_gtest(whole_body_controller_test
    SOURCES whole_body_controller_test.cc balance_modes_test.cc
    DEPS surefoot::wbc LABELS wbc)

  # No allocation per cycle in estimation, modes and WBC: this binary compiles those sources and
  # the model's with Eigen's malloc check (an assertion, hence -UNDEBUG).
  set(_wbc_rt_sources
      ${SUREFOOT_SOURCE_ROOT}/model/robot_model.cc ${SUREFOOT_SOURCE_ROOT}/model/algorithms.cc
      ${SUREFOOT_SOURCE_ROOT}/model/support_polygon.cc
      ${SUREFOOT_SOURCE_ROOT}/estimation/contact_estimator.cc
      ${SUREFOOT_SOURCE_ROOT}/estimation/contact_jacobians.cc
      ${SUREFOOT_SOURCE_ROOT}/estimation/momentum_observer.cc
      ${SUREFOOT_SOURCE_ROOT}/estimation/base_state_estimator.cc
      ${SUREFOOT_SOURCE_ROOT}/estimation/surface_normal.cc
      ${SUREFOOT_SOURCE_ROOT}/estimation/gyro_bias.cc
      ${SUREFOOT_SOURCE_ROOT}/estimation/estimator.cc
      ${SUREFOOT_SOURCE_ROOT}/wbc/whole_body_controller.cc
      ${SUREFOOT_SOURCE_ROOT}/wbc/balance_modes.cc
      ${SUREFOOT_SOURCE_ROOT}/wbc/wbc_rt_controller.cc
      ${SUREFOOT_SOURCE_ROOT}/wbc/qp/dense_qp_solver.cc)
  surefoot_add_gtest(wbc_no_alloc_test SOURCES wbc_no_alloc_test.cc ${_wbc_rt_sources}
    DEPS surefoot::config Eigen3::Eigen urdfdom::urdfdom_model LABELS wbc estimation)
  target_compile_definitions(wbc_no_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(wbc_no_alloc_test PRIVATE -UNDEBUG)
endif()
# ---- end wbc ----

# ---- surefoot-sim run --controller wbc (branch wbccfg) ----
if(TARGET surefoot_sim_main AND TARGET surefoot_sim_daemon)
  surefoot_add_gtest(wbc_sim_run_test SOURCES wbc_sim_run_test.cc LABELS wbc sim)
  target_compile_definitions(wbc_sim_run_test PRIVATE SUREFOOT_SIM="$<TARGET_FILE:surefoot_sim_main>")
  add_dependencies(wbc_sim_run_test surefoot_sim_main)
endif()
# ---- end wbccfg ----
