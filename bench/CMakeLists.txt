# Google Benchmark programs and the loop-jitter probe. Each block builds once its part exists.

# model: FK + foot Jacobians, RNEA, CRBA, CMM, leg IK.
if(TARGET surefoot_model)
  surefoot_add_benchmark(bench_model SOURCES bench_model.cc DEPS surefoot::model)
endif()
