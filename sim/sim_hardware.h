#pragma once
/// @file
/// hal::Hardware over the simulated robot: the controller talks to the simulator exactly as it
/// talks to the motor bus.
///
/// Time: SimHardware does not advance the world. Whoever owns the World steps it (the lock-step
/// scenario runner, or a pacing thread in the daemon), on the same thread as Read and Write. The
/// latched command is executed by the motor model at every physics step (1 kHz), as a motor driver
/// executes the last command it received.
///
/// Lifecycle (hal/hardware.h): Init validates the configuration; Configure makes Read available;
/// Activate latches command := the measured pose (PD at the measured angles with kp =
/// activate_kp, kd = damping kd, zero velocity and torque), so nothing jumps; Deactivate switches
/// to damping and, after `deactivate_damping`, off. Read before Configure and Write while not
/// active return CycleStatus::kError and change nothing.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "hal/hardware.h"
#include "model/robot_model.h"
#include "sim/motor_model.h"
#include "sim/robot_sim.h"
#include "sim/sensors.h"
#include "sim/world.h"

namespace surefoot::sim {

/// Everything SimHardware needs to know: a value.
struct SimHardwareConfig {
  std::array<MotorParams, model::kNumJoints> motors{};  ///< per joint, Surefoot order
  SensorConfig sensors;
  double activate_kp_nm_per_rad = 0.0;  ///< kp latched by Activate, >= 0
  std::chrono::nanoseconds deactivate_damping{std::chrono::milliseconds(500)};  ///< >= 0
  double max_temperature_c = 90.0;  ///< above this a joint reports kOverTemperature
};

/// The simulated hardware: an identity (non-copyable). `world` and `robot` must outlive it.
class SimHardware final : public hal::Hardware {
 public:
  /// Registers a pre-step hook on `world` that runs the motor model. Validation waits for Init.
  SimHardware(const SimHardwareConfig& config, World* world, RobotSim* robot, std::uint64_t seed);
  ~SimHardware() override;

  hal::TransitionStatus Init() override;
  hal::TransitionStatus Configure() override;
  hal::TransitionStatus Activate() override;
  hal::TransitionStatus Deactivate() override;
  hal::CycleStatus Read(hal::RobotState* state) override;
  hal::CycleStatus Write(const hal::RobotCommand& command) override;
  hal::Lifecycle lifecycle() const override { return lifecycle_; }
  std::string last_error() const override;

  /// The command the motors are executing now.
  const hal::RobotCommand& latched_command() const { return latched_; }
  /// Motor torques of the last physics step (before joint damping and friction), N m.
  const model::Vector12& motor_torques() const { return motor_torque_; }
  /// Motor temperatures, deg C.
  const model::Vector12& temperatures() const { return temperature_; }
  /// The sensors, available after a successful Init.
  const SensorModel& sensors() const { return *sensors_; }

 private:
  hal::TransitionStatus Fail(std::string message);
  void PreStep(double dt);

  SimHardwareConfig config_;
  World* world_;
  RobotSim* robot_;
  std::uint64_t seed_;
  std::optional<SensorModel> sensors_;
  bool initialised_ = false;
  hal::Lifecycle lifecycle_ = hal::Lifecycle::kUnconfigured;
  hal::RobotCommand latched_{};
  std::chrono::nanoseconds off_at_{-1};  // end of the damping after Deactivate; -1: none pending
  model::Vector12 motor_torque_ = model::Vector12::Zero();
  model::Vector12 temperature_ = model::Vector12::Zero();
  std::string transition_error_;
  const char* cycle_error_ = "";  // a literal: set on the real-time path without allocating
  int pre_step_hook_ = 0;
};

}  // namespace surefoot::sim
