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
  surefoot_add_gtest(whole_body_controller_test SOURCES whole_body_controller_test.cc
    DEPS surefoot::wbc LABELS wbc)
endif()
# ---- end wbc ----
