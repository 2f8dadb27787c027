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
surefoot_add_gtest(sim_robot_test
  SOURCES robot_sim_test.cc stand_controller_test.cc
  DEPS surefoot::sim
  LABELS sim)
surefoot_add_gtest(sim_stand_alloc_test
  SOURCES stand_controller_alloc_test.cc
  DEPS surefoot::sim
  LABELS sim)
surefoot_add_gtest(sim_simulation_test
  SOURCES simulation_test.cc
  DEPS surefoot::sim
  LABELS sim)
surefoot_add_gtest(sim_runner_test
  SOURCES runner_test.cc
  DEPS surefoot::sim
  LABELS sim)
# ---- end simworld ----
