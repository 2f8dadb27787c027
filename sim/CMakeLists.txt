# sim: the ODE simulator: the world built from the URDF, the robot, motors, sensors, SimHardware
# (hal::Hardware) and its wall-clock-paced form, telemetry and the scenario runner; and the
# terrain branch's terrains, scenario files and elevation map (block below).

# ---- terrain, scenarios, elevation map (branch simterrain) ----
set(SUREFOOT_SIM_TERRAIN_SOURCES
    terrain.cc
    scenario.cc
    elevation_map.cc)
set(SUREFOOT_SIM_TERRAIN_DEPS surefoot::config PkgConfig::ODE Eigen3::Eigen)
# ---- end simterrain ----

# ---- evaluation: terrain.json of every run (in sim), suites, summaries, plots (branch eval) ----
set(SUREFOOT_SIM_EVAL_RUN_SOURCES eval/json.cc eval/terrain_json.cc)
# ---- end eval ----

# ---- world, robot, hardware, runner (branch simworld) ----
set(SUREFOOT_SIM_WORLD_SOURCES
    world.cc
    robot_sim.cc
    motor_model.cc
    sensors.cc
    sim_hardware.cc
    sim_config.cc
    telemetry.cc
    simulation.cc
    paced_sim_hardware.cc
    scenario_runner.cc
    cli_args.cc
    run_judge.cc)
set(SUREFOOT_SIM_WORLD_DEPS surefoot::model surefoot::hal surefoot::config PkgConfig::ODE Eigen3::Eigen)
# ---- end simworld ----

surefoot_add_library(sim
  SOURCES ${SUREFOOT_SIM_TERRAIN_SOURCES} ${SUREFOOT_SIM_WORLD_SOURCES}
          ${SUREFOOT_SIM_EVAL_RUN_SOURCES}
  DEPS ${SUREFOOT_SIM_TERRAIN_DEPS} ${SUREFOOT_SIM_WORLD_DEPS})

# The simulator's adapters of the controllers above it: the daemon's controller assembly
# (sim::Controller over daemon::LockStepScheduler) and the WBC alone after the daemon's stand-up
# (surefoot-sim run --controller wbc); the simulated elevation map fed to a running daemon and the
# `vfa` command (both write into daemon::MapSource). The sim library itself must not depend on
# daemon/ or wbc/.
surefoot_add_library(sim_daemon
  SOURCES daemon_controller.cc wbc_controller.cc sim_map_feed.cc vfa_command.cc
  DEPS surefoot::sim surefoot::daemon surefoot::wbc)

# The motor-bus emulator (surefoot-sim emulate) speaks hal/can's codecs over its sockets.
if(TARGET surefoot_hal_can)
  surefoot_add_library(sim_can SOURCES can_emulator.cc DEPS surefoot::sim surefoot::hal_can)
endif()

# ---- evaluation (branch eval): surefoot-sim eval and plot; the plotting script ----
surefoot_add_library(sim_eval SOURCES eval/suite.cc eval/summary.cc eval/plots.cc
  eval/eval_command.cc DEPS surefoot::sim yaml-cpp)
target_compile_definitions(surefoot_sim_eval PRIVATE
  SUREFOOT_PLOTS_SOURCE_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plots/surefoot_plots.py")
install(FILES plots/surefoot_plots.py DESTINATION ${CMAKE_INSTALL_DATADIR}/surefoot/plots)
# ---- end eval ----

# surefoot-sim: headless scenario runs with the daemon's controller or the WBC in lock-step;
# suites and plots; emulate.
add_executable(surefoot_sim_main surefoot_sim_main.cc)
set_target_properties(surefoot_sim_main PROPERTIES OUTPUT_NAME surefoot-sim)
target_link_libraries(surefoot_sim_main PRIVATE surefoot::sim surefoot::sim_daemon
  surefoot::sim_eval)
install(TARGETS surefoot_sim_main RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
surefoot_target_defaults(surefoot_sim_main)
if(TARGET surefoot_sim_can)
  target_link_libraries(surefoot_sim_main PRIVATE surefoot::sim_can)
  target_compile_definitions(surefoot_sim_main PRIVATE SUREFOOT_HAVE_SIM_CAN=1)
endif()
