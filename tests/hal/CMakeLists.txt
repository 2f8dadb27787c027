# Tests of hal/ (LABELS hal): the Hardware lifecycle rules, checked through SimHardware.
if(TARGET surefoot_sim)
  surefoot_add_gtest(hal_sim_hardware_test
    SOURCES sim_hardware_lifecycle_test.cc
    DEPS surefoot::sim
    LABELS hal)
  surefoot_add_gtest(hal_sim_hardware_alloc_test
    SOURCES sim_hardware_alloc_test.cc
    DEPS surefoot::sim
    LABELS hal)
endif()
