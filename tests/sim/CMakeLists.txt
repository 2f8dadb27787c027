# Tests of sim/ (LABELS sim). The terrain branch (simterrain) owns the block marked as theirs.

# ---- terrain, scenarios, elevation map (branch simterrain) ----
surefoot_add_gtest(sim_terrain_test
  SOURCES terrain_planks_test.cc terrain_foam_test.cc terrain_rocks_test.cc terrain_seed_test.cc
          terrain_steps_test.cc
  DEPS surefoot::sim
  LABELS sim)
surefoot_add_gtest(sim_scenario_test
  SOURCES scenario_loader_test.cc
  DEPS surefoot::sim
  LABELS sim)
surefoot_add_gtest(sim_elevation_map_test
  SOURCES elevation_map_test.cc
  DEPS surefoot::sim
  LABELS sim)
surefoot_add_gtest(sim_terrain_alloc_test
  SOURCES terrain_alloc_test.cc
  DEPS surefoot::sim
  LABELS sim)
# ---- end simterrain ----

# ---- world, robot, hardware, runner (branch simworld) ----
surefoot_add_gtest(sim_world_test
  SOURCES world_test.cc motor_model_test.cc sensors_test.cc sim_config_test.cc
  DEPS surefoot::sim
  LABELS sim)
# ---- collision geometry, trapped legs, falls (branch simgeom) ----
surefoot_add_gtest(sim_geometry_test
  SOURCES robot_geometry_test.cc run_judge_test.cc
  DEPS surefoot::sim
  LABELS sim)
# ---- end simgeom ----
# These run the daemon's controller assembly (sim/daemon_controller.h) on the ODE robot.
surefoot_add_gtest(sim_robot_test
  SOURCES robot_sim_test.cc daemon_controller_test.cc
  DEPS surefoot::sim_daemon
  LABELS sim)
surefoot_add_gtest(sim_daemon_controller_alloc_test
  SOURCES daemon_controller_alloc_test.cc
  DEPS surefoot::sim_daemon
  LABELS sim)
# The simulated elevation map fed to the controller (surefootd --hal sim and lock-step).
surefoot_add_gtest(sim_map_feed_test
  SOURCES sim_map_feed_test.cc
  DEPS surefoot::sim_daemon
  LABELS sim)
surefoot_add_gtest(sim_simulation_test
  SOURCES simulation_test.cc
  DEPS surefoot::sim_daemon
  LABELS sim)
surefoot_add_gtest(sim_runner_test
  SOURCES runner_test.cc
  DEPS surefoot::sim_daemon
  LABELS sim)
surefoot_add_gtest(sim_cli_args_test
  SOURCES cli_args_test.cc
  DEPS surefoot::sim
  LABELS sim)
# ---- end simworld ----

# ---- the motor-bus emulator (branch hil2) ----
if(TARGET surefoot_sim_can)
  surefoot_add_gtest(sim_can_emulator_test SOURCES can_emulator_test.cc
    DEPS surefoot::sim_can LABELS sim)
  surefoot_add_gtest(sim_emulator_stand_up_test SOURCES emulator_stand_up_test.cc
    DEPS surefoot::sim_can surefoot::sim_daemon LABELS sim)
endif()
# ---- end hil2 ----

# surefoot-sim's command line: run --help, emulate --help, a bad option.
if(TARGET surefoot_sim_main)
  add_test(NAME sim.surefoot_sim_help
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/surefoot_sim_help_test.sh $<TARGET_FILE:surefoot_sim_main>
    WORKING_DIRECTORY ${SUREFOOT_SOURCE_ROOT})
  set_tests_properties(sim.surefoot_sim_help PROPERTIES LABELS sim TIMEOUT 60)
endif()

# ---- evaluation: suites, summaries, surefoot-sim eval and plot (branch eval) ----
surefoot_add_gtest(sim_eval_suite_test SOURCES eval_suite_test.cc DEPS surefoot::sim_eval
  LABELS sim)
if(TARGET surefoot_sim_main)
  # These run the real surefoot-sim (its runs are its child processes).
  surefoot_add_gtest(sim_eval_command_test SOURCES eval_command_test.cc DEPS surefoot::sim_eval
    LABELS sim TIMEOUT 900)
  target_compile_definitions(sim_eval_command_test PRIVATE
    SUREFOOT_SIM="$<TARGET_FILE:surefoot_sim_main>")
  add_dependencies(sim_eval_command_test surefoot_sim_main)
  surefoot_add_gtest(sim_eval_plot_test SOURCES eval_plot_test.cc LABELS sim TIMEOUT 300)
  target_compile_definitions(sim_eval_plot_test PRIVATE
    SUREFOOT_SIM="$<TARGET_FILE:surefoot_sim_main>")
  add_dependencies(sim_eval_plot_test surefoot_sim_main)
endif()
# ---- end eval ----
