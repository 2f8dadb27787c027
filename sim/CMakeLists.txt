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
    run_judge.cc)
set(SUREFOOT_SIM_WORLD_DEPS surefoot::model surefoot::hal surefoot::config PkgConfig::ODE Eigen3::Eigen)
# ---- end simworld ----

surefoot_add_library(sim
  SOURCES ${SUREFOOT_SIM_TERRAIN_SOURCES} ${SUREFOOT_SIM_WORLD_SOURCES}
  DEPS ${SUREFOOT_SIM_TERRAIN_DEPS} ${SUREFOOT_SIM_WORLD_DEPS})

# The simulator's adapters of the controllers above it: the daemon's controller assembly
# (sim::Controller over daemon::LockStepScheduler) and the WBC alone after the daemon's stand-up
# (surefoot-sim run --controller wbc). The sim library itself must not depend on daemon/ or wbc/.
surefoot_add_library(sim_daemon SOURCES daemon_controller.cc wbc_controller.cc
  DEPS surefoot::sim surefoot::daemon surefoot::wbc)

# The motor-bus emulator (surefoot-sim emulate) speaks hal/can's codecs over its sockets.
if(TARGET surefoot_hal_can)
  surefoot_add_library(sim_can SOURCES can_emulator.cc DEPS surefoot::sim surefoot::hal_can)
endif()

# surefoot-sim: headless scenario runs with the daemon's controller or the WBC in lock-step;
# emulate.
add_executable(surefoot_sim_main surefoot_sim_main.cc)
set_target_properties(surefoot_sim_main PROPERTIES OUTPUT_NAME surefoot-sim)
target_link_libraries(surefoot_sim_main PRIVATE surefoot::sim surefoot::sim_daemon)
surefoot_target_defaults(surefoot_sim_main)
if(TARGET surefoot_sim_can)
  target_link_libraries(surefoot_sim_main PRIVATE surefoot::sim_can)
  target_compile_definitions(surefoot_sim_main PRIVATE SUREFOOT_HAVE_SIM_CAN=1)
endif()
