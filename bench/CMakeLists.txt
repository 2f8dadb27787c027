# Google Benchmark programs and the loop-jitter probe. Each block builds once its part exists.

if(TARGET surefoot_hal_can)
  surefoot_add_benchmark(bench_can SOURCES bench_can.cc DEPS surefoot::hal_can)
endif()
