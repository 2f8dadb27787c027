#include "sim/sim_hardware.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace surefoot::sim {
namespace {

bool IsFinite(const hal::JointCommand& c) {
  return std::isfinite(c.position) && std::isfinite(c.velocity) && std::isfinite(c.kp) &&
         std::isfinite(c.kd) && std::isfinite(c.torque);
}

bool IsKnownMode(hal::CommandMode mode) {
  switch (mode) {
    case hal::CommandMode::kOff:
    case hal::CommandMode::kDamping:
    case hal::CommandMode::kTorque:
    case hal::CommandMode::kPd:
      return true;
  }
  return false;
}

}  // namespace

SimHardware::SimHardware(const SimHardwareConfig& config, World* world, RobotSim* robot,
                         std::uint64_t seed)
    : config_(config), world_(world), robot_(robot), seed_(seed) {
  temperature_.setConstant(config_.sensors.ambient_temperature_c);
  pre_step_hook_ = world_->AddPreStepHook([this](double dt) { PreStep(dt); });
}

SimHardware::~SimHardware() { world_->RemoveHook(pre_step_hook_); }

hal::TransitionStatus SimHardware::Fail(std::string message) {
  transition_error_ = std::move(message);
  return hal::TransitionStatus::kError;
}

hal::TransitionStatus SimHardware::Init() {
  if (lifecycle_ != hal::Lifecycle::kUnconfigured)
    return Fail("Init: hardware is already configured");
  try {
    for (int j = 0; j < model::kNumJoints; ++j) {
      Validate(config_.motors[static_cast<std::size_t>(j)],
               std::string(model::JointName(j)).c_str());
    }
    if (!(config_.activate_kp_nm_per_rad >= 0.0) ||
        !std::isfinite(config_.activate_kp_nm_per_rad)) {
      throw std::invalid_argument("sim hardware: activate_kp_nm_per_rad = " +
                                  std::to_string(config_.activate_kp_nm_per_rad) +
                                  " is out of range (allowed >= 0)");
    }
    if (config_.deactivate_damping.count() < 0) {
      throw std::invalid_argument("sim hardware: deactivate_damping_s is negative (allowed >= 0)");
    }
    sensors_.emplace(config_.sensors, seed_);
  } catch (const std::invalid_argument& error) {
    return Fail(std::string("Init: ") + error.what());
  }
  for (int j = 0; j < model::kNumJoints; ++j) {
    robot_->SetJointCoulombFriction(
        j, config_.motors[static_cast<std::size_t>(j)].coulomb_friction_nm);
  }
  temperature_.setConstant(config_.sensors.ambient_temperature_c);
  initialised_ = true;
  transition_error_.clear();
  return hal::TransitionStatus::kOk;
}

hal::TransitionStatus SimHardware::Configure() {
  if (!initialised_) return Fail("Configure: Init has not succeeded");
  if (lifecycle_ == hal::Lifecycle::kActive)
    return Fail("Configure: hardware is active (Deactivate first)");
  lifecycle_ = hal::Lifecycle::kInactive;
  return hal::TransitionStatus::kOk;
}

hal::TransitionStatus SimHardware::Activate() {
  if (lifecycle_ != hal::Lifecycle::kInactive) {
    return Fail(std::string("Activate: hardware is ") + std::string(hal::ToString(lifecycle_)) +
                " (Configure first)");
  }
  hal::RobotState measured;
  sensors_->Sample(robot_->truth(), motor_torque_, temperature_, world_->config().gravity_mps2,
                   world_->time(), &measured);
  latched_.stamp = world_->time();
  for (int j = 0; j < model::kNumJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    latched_.joints[k] =
        hal::JointCommand{hal::CommandMode::kPd,          measured.joints[k].position,       0.0,
                          config_.activate_kp_nm_per_rad, config_.motors[k].damping_kd_nm_s, 0.0};
  }
  off_at_ = std::chrono::nanoseconds(-1);
  lifecycle_ = hal::Lifecycle::kActive;
  return hal::TransitionStatus::kOk;
}

hal::TransitionStatus SimHardware::Deactivate() {
  if (lifecycle_ != hal::Lifecycle::kActive) {
    return Fail(std::string("Deactivate: hardware is ") + std::string(hal::ToString(lifecycle_)));
  }
  latched_.stamp = world_->time();
  for (hal::JointCommand& joint : latched_.joints) {
    joint = hal::JointCommand{hal::CommandMode::kDamping, 0.0, 0.0, 0.0, 0.0, 0.0};
  }
  off_at_ = world_->time() + config_.deactivate_damping;
  lifecycle_ = hal::Lifecycle::kInactive;
  return hal::TransitionStatus::kOk;
}

hal::CycleStatus SimHardware::Read(hal::RobotState* state) {
  if (lifecycle_ == hal::Lifecycle::kUnconfigured) {
    cycle_error_ = "Read: hardware is not configured";
    return hal::CycleStatus::kError;
  }
  sensors_->Sample(robot_->truth(), motor_torque_, temperature_, world_->config().gravity_mps2,
                   world_->time(), state);
  hal::CycleStatus status = hal::CycleStatus::kOk;
  for (int j = 0; j < model::kNumJoints; ++j) {
    if (temperature_[j] > config_.max_temperature_c) {
      state->joints[static_cast<std::size_t>(j)].faults |= hal::kOverTemperature;
      status = hal::CycleStatus::kDegraded;
    }
  }
  return status;
}

hal::CycleStatus SimHardware::Write(const hal::RobotCommand& command) {
  if (lifecycle_ != hal::Lifecycle::kActive) {
    cycle_error_ = "Write: hardware is not active";
    return hal::CycleStatus::kError;
  }
  for (const hal::JointCommand& joint : command.joints) {
    if (!IsKnownMode(joint.mode) || !IsFinite(joint) || joint.kp < 0.0 || joint.kd < 0.0) {
      cycle_error_ = "Write: a joint command is not finite, has an unknown mode or a negative gain";
      return hal::CycleStatus::kError;
    }
  }
  latched_ = command;
  return hal::CycleStatus::kOk;
}

std::string SimHardware::last_error() const {
  if (!transition_error_.empty()) return transition_error_;
  return cycle_error_;
}

void SimHardware::PreStep(double dt) {
  if (off_at_.count() >= 0 && world_->time() >= off_at_) {
    for (hal::JointCommand& joint : latched_.joints) joint.mode = hal::CommandMode::kOff;
    off_at_ = std::chrono::nanoseconds(-1);
  }
  const RobotTruth& truth = robot_->truth();
  model::Vector12 joint_torque;
  const double time_constant = config_.sensors.temperature_time_constant_s;
  const double decay = time_constant > 0.0 ? std::min(1.0, dt / time_constant) : 1.0;
  for (int j = 0; j < model::kNumJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const MotorParams& params = config_.motors[k];
    motor_torque_[j] = CalcMotorTorque(params, latched_.joints[k], truth.q[j], truth.qd[j]);
    joint_torque[j] = CalcJointTorque(params, motor_torque_[j], truth.qd[j]);
    const double target =
        config_.sensors.ambient_temperature_c +
        config_.sensors.temperature_rise_c_per_nm2 * motor_torque_[j] * motor_torque_[j];
    temperature_[j] += decay * (target - temperature_[j]);
  }
  robot_->AddJointTorques(joint_torque);
}

}  // namespace surefoot::sim
