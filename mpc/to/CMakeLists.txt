# mpc/to: the stride trajectory optimisation with Ipopt over the same problem, and the GRF envelope.
surefoot_add_library(mpc_to
  SOURCES
    grf_envelope.cc
    stride_optimizer.cc
    transcription.cc
  DEPS surefoot::mpc_ocp PkgConfig::IPOPT)
