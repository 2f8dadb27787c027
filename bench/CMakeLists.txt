# Google Benchmark programs and the loop-jitter probe. Each block builds once its part exists.

# model: FK + foot Jacobians, RNEA, CRBA, CMM, leg IK.
if(TARGET surefoot_model)
  surefoot_add_benchmark(bench_model SOURCES bench_model.cc DEPS surefoot::model)
endif()

# hal/can: MIT motor codec encode/decode, IMU frame assembly.
if(TARGET surefoot_hal_can)
  surefoot_add_benchmark(bench_can SOURCES bench_can.cc DEPS surefoot::hal_can)
endif()

if(TARGET surefoot_wbc)
  # DenseQpSolver on the WBC's force-distribution QP (median and p99 per solve).
  surefoot_add_benchmark(bench_qp SOURCES bench_qp.cc DEPS surefoot::wbc)
endif()

if(TARGET surefoot_wbc)
  # One WBC cycle (modes + WholeBodyController) and one Estimator cycle: median and p99.
  surefoot_add_benchmark(bench_wbc SOURCES bench_wbc.cc DEPS surefoot::wbc surefoot::estimation)
endif()
