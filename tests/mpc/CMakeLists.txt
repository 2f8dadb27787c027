surefoot_add_gtest(mpc_ocp_derivatives_test SOURCES ocp_derivatives_test.cc DEPS surefoot::mpc_ocp LABELS mpc)
surefoot_add_gtest(mpc_plan_test SOURCES plan_test.cc DEPS surefoot::mpc_ocp LABELS mpc)
surefoot_add_gtest(mpc_riccati_test SOURCES riccati_test.cc DEPS surefoot::mpc_sqp LABELS mpc)
surefoot_add_gtest(mpc_centroidal_lq_solver_test SOURCES centroidal_lq_solver_test.cc DEPS surefoot::mpc_sqp LABELS mpc)
surefoot_add_gtest(mpc_sqp_solver_test SOURCES sqp_solver_test.cc DEPS surefoot::mpc_sqp LABELS mpc)
surefoot_add_gtest(mpc_sqp_no_allocation_test SOURCES sqp_no_allocation_test.cc DEPS surefoot::mpc_sqp LABELS mpc)

# mpc/to: the stride TO (Ipopt) and the GRF envelope.
surefoot_add_gtest(mpc_to_test SOURCES to_transcription_test.cc to_stride_test.cc to_sqp_agreement_test.cc
  DEPS surefoot::mpc_to surefoot::mpc_sqp LABELS mpc)
