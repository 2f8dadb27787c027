# Google Benchmark programs and the loop-jitter probe. Each block builds once its part exists.

# model: FK + foot Jacobians, RNEA, CRBA, CMM, leg IK.
if(TARGET surefoot_model)
  surefoot_add_benchmark(bench_model SOURCES bench_model.cc DEPS surefoot::model)
endif()

# hal/can: MIT motor codec encode/decode, IMU frame assembly.
if(TARGET surefoot_hal_can)
  surefoot_add_benchmark(bench_can SOURCES bench_can.cc DEPS surefoot::hal_can)
endif()

# sim: real-time factor of the plank scenario with the robot standing (QuickStep and dWorldStep).
if(TARGET surefoot_sim)
  surefoot_add_benchmark(bench_sim SOURCES bench_sim.cc DEPS surefoot::sim)
endif()
