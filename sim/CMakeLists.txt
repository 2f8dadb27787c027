# sim: the ODE simulator.
# This file is owned by the world branch (simworld); the block below is the terrain branch's part
# (terrains, scenarios, the elevation map), to be merged into theirs as one source list.

# ---- terrain, scenarios, elevation map (branch simterrain) ----
set(SUREFOOT_SIM_TERRAIN_SOURCES
    terrain.cc
    scenario.cc
    elevation_map.cc)
set(SUREFOOT_SIM_TERRAIN_DEPS surefoot::config PkgConfig::ODE Eigen3::Eigen)
# ---- end simterrain ----

surefoot_add_library(sim SOURCES ${SUREFOOT_SIM_TERRAIN_SOURCES} DEPS ${SUREFOOT_SIM_TERRAIN_DEPS})
