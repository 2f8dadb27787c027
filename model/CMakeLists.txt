# model: URDF -> immutable RobotModel + RobotData workspace; kinematics, dynamics, leg IK.
surefoot_add_library(model
  SOURCES robot_model.cc algorithms.cc support_polygon.cc
  DEPS Eigen3::Eigen urdfdom::urdfdom_model)

# surefoot-model: prints the model a URDF gives (the demo until the simulator exists).
add_executable(surefoot_model_main surefoot_model_main.cc)
set_target_properties(surefoot_model_main PROPERTIES OUTPUT_NAME surefoot-model)
target_link_libraries(surefoot_model_main PRIVATE surefoot::model)
surefoot_target_defaults(surefoot_model_main)
