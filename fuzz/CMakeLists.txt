# Fuzz drivers, one per parser at a boundary (label fuzz). By default each target is linked with
# the seeded mutation loop (seeded_main.cc) and runs in the default tests for a bounded number
# of inputs from its seeds; SUREFOOT_LIBFUZZER=ON (with clang) links libFuzzer instead, for long
# coverage-guided runs (scripts/run-fuzz.sh).
option(SUREFOOT_LIBFUZZER "Build the fuzz targets against libFuzzer (clang)" OFF)
set(SUREFOOT_FUZZ_ITERATIONS 3000 CACHE STRING "Inputs per fuzz target in the default tests")

# target: seeds (files or folders, relative to the source root)
set(fuzz_yaml_config_SEEDS config/robot.yaml config/controller.yaml config/sim.yaml)
set(fuzz_scenario_SEEDS config/scenarios)
set(fuzz_urdf_SEEDS config/aliengo.urdf)
set(fuzz_can_frame_SEEDS fuzz/seeds/can_frame)
set(fuzz_dds_command_SEEDS fuzz/seeds/dds_command)
set(fuzz_yaml_config_DEPS surefoot::config)
set(fuzz_scenario_DEPS surefoot::sim)
set(fuzz_urdf_DEPS surefoot::model)
set(fuzz_can_frame_DEPS surefoot::config)
set(fuzz_dds_command_DEPS surefoot::command_validator)

set(targets fuzz_yaml_config fuzz_urdf fuzz_dds_command)
if(TARGET surefoot_sim)
  list(APPEND targets fuzz_scenario)
endif()
if(TARGET surefoot_hal_can)
  list(APPEND targets fuzz_can_frame)
  set(fuzz_can_frame_DEPS surefoot::hal_can)
endif()

foreach(target ${targets})
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE ${${target}_DEPS})
  target_include_directories(${target} PRIVATE ${SUREFOOT_SOURCE_ROOT})
  target_compile_definitions(${target} PRIVATE SUREFOOT_SOURCE_DIR="${SUREFOOT_SOURCE_ROOT}")
  surefoot_target_defaults(${target})
  if(SUREFOOT_LIBFUZZER)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE seeded_main.cc)
    set(seeds)
    foreach(seed ${${target}_SEEDS})
      list(APPEND seeds ${SUREFOOT_SOURCE_ROOT}/${seed})
    endforeach()
    add_test(NAME ${target}_seeded
      COMMAND ${target} --iterations ${SUREFOOT_FUZZ_ITERATIONS} --seed 1 --seconds 120 ${seeds}
      WORKING_DIRECTORY ${SUREFOOT_SOURCE_ROOT})
    set_tests_properties(${target}_seeded PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()
