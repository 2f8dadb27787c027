# sim: the ODE world built from the URDF, the robot, motors, sensors, SimHardware (hal::Hardware),
# the stand controller, telemetry and the scenario runner (surefoot-sim).
surefoot_add_library(sim
  SOURCES world.cc sim_config.cc robot_sim.cc motor_model.cc sensors.cc sim_hardware.cc stand_controller.cc
          telemetry.cc
  DEPS surefoot::model surefoot::hal surefoot::config PkgConfig::ODE Eigen3::Eigen)
