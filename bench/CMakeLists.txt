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

# daemon: the loop-jitter probe (period error at 250 Hz, with and without a CPU hog).
if(TARGET surefoot_daemon)
  surefoot_add_benchmark(bench_jitter SOURCES bench_jitter.cc DEPS surefoot::daemon)
endif()

# mpc: one real-time SQP iteration of the 67-stage crawl MPC (median, p99); the same problem and
# the full-stride TO by Ipopt (mpc/to).
if(TARGET surefoot_mpc_sqp)
  surefoot_add_benchmark(bench_mpc SOURCES bench_mpc.cc DEPS surefoot::mpc_sqp surefoot::mpc_to)
endif()

# dds: command to hand-off, command round trip, telemetry rate sustained; with the daemon's
# tests' FakeHardware also command and e-stop to the rt thread (tests/dds/rt_wiring.h).
if(TARGET surefoot_dds_bridge)
  surefoot_add_benchmark(bench_dds SOURCES bench_dds.cc DEPS surefoot::dds_bridge)
  if(TARGET surefoot_daemon_testing)
    target_link_libraries(bench_dds PRIVATE surefoot_daemon_testing surefoot::daemon_dds)
    target_compile_definitions(bench_dds PRIVATE SUREFOOT_BENCH_RT_WIRING=1)
  endif()
  # The secure variants use the DDS Security test PKI that tests/dds makes.
  if(TARGET dds_test_pki)
    get_target_property(pki dds_test_pki SUREFOOT_PKI_DIR)
    target_compile_definitions(bench_dds PRIVATE SUREFOOT_BENCH_PKI="${pki}")
    add_dependencies(bench_dds dds_test_pki)
  endif()
endif()

# sim: real-time factor of the plank scenario with the robot standing (QuickStep and dWorldStep).
if(TARGET surefoot_sim_daemon)
  surefoot_add_benchmark(bench_sim SOURCES bench_sim.cc DEPS surefoot::sim_daemon)
endif()

# wbc: one WBC cycle (modes + WholeBodyController) and one Estimator cycle (median, p99).
if(TARGET surefoot_wbc)
  surefoot_add_benchmark(bench_wbc SOURCES bench_wbc.cc DEPS surefoot::wbc surefoot::estimation)
endif()

# walk: one CrawlWalker::Step (rolling crawl plan + one real-time SQP iteration), median and p99.
if(TARGET surefoot_mpc_walk)
  surefoot_add_benchmark(bench_walk SOURCES bench_walk.cc DEPS surefoot::mpc_walk surefoot::config)
endif()

# sim: the motor-bus emulator's round trip, command frame to reply: its frame handling in process,
# and over vcan0 where it exists.
if(TARGET surefoot_sim_can)
  surefoot_add_benchmark(bench_emulator SOURCES bench_emulator.cc DEPS surefoot::sim_can)
endif()

# probing: the stride TO as the planner thread runs it, one state machine step, and one probing
# walker step (machine + plan + real-time SQP iteration), median and p99.
if(TARGET surefoot_probing)
  surefoot_add_benchmark(bench_probing SOURCES bench_probing.cc DEPS surefoot::probing surefoot::config)
  target_include_directories(bench_probing PRIVATE ${SUREFOOT_SOURCE_ROOT})
endif()
