# Tests of model/: loading and validation, algorithm cross-checks, leg IK, the support triangle,
# no allocation, the program.
surefoot_add_gtest(model_test
  SOURCES robot_model_test.cc dynamics_test.cc leg_kinematics_test.cc support_polygon_test.cc
  DEPS surefoot::model urdfdom::urdfdom_model GTest::gmock
  LABELS model)
# Its own binary: it replaces the global operator new to count allocations, and compiles the
# model's sources with Eigen's malloc check (an assertion, hence -UNDEBUG), the library being
# built without it.
surefoot_add_gtest(model_no_allocation_test
  SOURCES no_allocation_test.cc ${SUREFOOT_SOURCE_ROOT}/model/robot_model.cc
          ${SUREFOOT_SOURCE_ROOT}/model/algorithms.cc ${SUREFOOT_SOURCE_ROOT}/model/support_polygon.cc
  DEPS Eigen3::Eigen urdfdom::urdfdom_model
  LABELS model)
target_compile_definitions(model_no_allocation_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(model_no_allocation_test PRIVATE -UNDEBUG)

add_test(NAME model.surefoot_model_program
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/surefoot_model_program_test.sh $<TARGET_FILE:surefoot_model_main>
  WORKING_DIRECTORY ${SUREFOOT_SOURCE_ROOT})
set_tests_properties(model.surefoot_model_program PROPERTIES LABELS model TIMEOUT 60)
