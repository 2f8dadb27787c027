# terrain: the elevation map and the VFA on synthetic maps (label terrain).
if(TARGET surefoot_terrain)
  surefoot_add_gtest(terrain_vfa_test
    SOURCES vfa_test.cc
    DEPS surefoot::terrain
    LABELS terrain)

  # No allocation in Adapt: the library's sources compiled here with Eigen's malloc check (an
  # assertion, hence -UNDEBUG) rather than linked from the library built without.
  surefoot_add_gtest(terrain_vfa_no_alloc_test
    SOURCES vfa_no_alloc_test.cc
            ${SUREFOOT_SOURCE_ROOT}/terrain/vfa.cc
            ${SUREFOOT_SOURCE_ROOT}/terrain/elevation_map.cc
    DEPS surefoot::model
    LABELS terrain)
  target_compile_definitions(terrain_vfa_no_alloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(terrain_vfa_no_alloc_test PRIVATE -UNDEBUG)
endif()
