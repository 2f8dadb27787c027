# Google Benchmark programs and the loop-jitter probe. Each block builds once its part exists.

# ---- daemon: the loop-jitter probe (period error at 250 Hz, with and without a CPU hog) ----
if(TARGET surefoot_daemon)
  surefoot_add_benchmark(bench_jitter SOURCES bench_jitter.cc DEPS surefoot::daemon)
endif()

# ---- dds: command-to-hand-off latency, command round trip, telemetry rate sustained ----
if(TARGET surefoot_dds_bridge)
  surefoot_add_benchmark(bench_dds SOURCES bench_dds.cc DEPS surefoot::dds_bridge)
endif()
