# sim: the ODE simulator: the world built from the URDF, the robot, motors, sensors, SimHardware
# (hal::Hardware), the stand controller, telemetry and the scenario runner (surefoot-sim); and the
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
    stand_controller.cc
    telemetry.cc
    simulation.cc
    scenario_runner.cc)
set(SUREFOOT_SIM_WORLD_DEPS surefoot::model surefoot::hal surefoot::config PkgConfig::ODE Eigen3::Eigen)
# ---- end simworld ----

surefoot_add_library(sim
  SOURCES ${SUREFOOT_SIM_TERRAIN_SOURCES} ${SUREFOOT_SIM_WORLD_SOURCES}
  DEPS ${SUREFOOT_SIM_TERRAIN_DEPS} ${SUREFOOT_SIM_WORLD_DEPS})

# surefoot-sim: headless scenario runs.
add_executable(surefoot_sim_main surefoot_sim_main.cc)
set_target_properties(surefoot_sim_main PROPERTIES OUTPUT_NAME surefoot-sim)
target_link_libraries(surefoot_sim_main PRIVATE surefoot::sim)
surefoot_target_defaults(surefoot_sim_main)
