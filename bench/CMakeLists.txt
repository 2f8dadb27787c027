# Google Benchmark programs and the loop-jitter probe. Each block builds once its part exists.

if(TARGET surefoot_wbc)
  # DenseQpSolver on the WBC's force-distribution QP (median and p99 per solve).
  surefoot_add_benchmark(bench_qp SOURCES bench_qp.cc DEPS surefoot::wbc)
endif()
