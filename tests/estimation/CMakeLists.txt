if(TARGET surefoot_estimation)
  surefoot_add_gtest(contact_estimator_test
    SOURCES contact_estimator_test.cc
    DEPS surefoot::estimation
    LABELS estimation)

  # No allocation in the per-cycle updates: the contact-force sources are compiled here with
  # Eigen's malloc check (an assertion, hence -UNDEBUG) rather than linked from the library built
  # without.
  surefoot_add_gtest(contact_estimator_no_alloc_test
    SOURCES contact_estimator_no_alloc_test.cc
            ${SUREFOOT_SOURCE_ROOT}/estimation/contact_estimator.cc
            ${SUREFOOT_SOURCE_ROOT}/estimation/contact_jacobians.cc
    DEPS surefoot::model surefoot::config
    LABELS estimation)
  target_compile_definitions(contact_estimator_no_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(contact_estimator_no_alloc_test PRIVATE -UNDEBUG)
endif()

# ---- momentum observer, base state filter, surface normal (branch wbc) ----
if(TARGET surefoot_estimation)
  surefoot_add_gtest(estimation_wbc_parts_test
    SOURCES momentum_observer_test.cc base_state_estimator_test.cc surface_normal_test.cc
            gyro_bias_test.cc
    DEPS surefoot::estimation LABELS estimation)
endif()
# ---- end wbc ----
