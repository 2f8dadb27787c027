#include "daemon/safety_supervisor.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::daemon {
namespace {

constexpr std::uint32_t kSilentFlags = hal::kNotReporting | hal::kBusError;
constexpr std::uint32_t kMotorFaultFlags = hal::kOverTemperature | hal::kOverCurrent |
                                           hal::kOverVoltage | hal::kUnderVoltage |
                                           hal::kEncoderFault | hal::kOutOfRange;

std::string JointField(const config::RobotConfig& robot, int joint) {
  const auto& name = robot.joints[static_cast<std::size_t>(joint)].name;
  return "robot config: joints[" + std::to_string(joint) + "]" +
         (name.empty() ? std::string() : " (" + name + ")");
}

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Clamps `value` into [lo, hi]; returns true if it changed.
bool Clamp(double& value, double lo, double hi) {
  const double clamped = std::clamp(value, lo, hi);
  const bool changed = clamped != value;
  value = clamped;
  return changed;
}

}  // namespace

std::string_view ToString(Fault fault) {
  switch (fault) {
    case Fault::kNone: return "none";
    case Fault::kEStop: return "e-stop";
    case Fault::kReadError: return "hal read error";
    case Fault::kWriteError: return "hal write error";
    case Fault::kJointNotReporting: return "joint not reporting";
    case Fault::kStaleState: return "stale state";
    case Fault::kImuTimeout: return "imu timeout";
    case Fault::kMotorFault: return "motor fault";
    case Fault::kPositionLimit: return "position limit";
    case Fault::kVelocityLimit: return "velocity limit";
    case Fault::kTorqueLimit: return "torque limit";
    case Fault::kBadCommand: return "bad command";
  }
  return "unknown";
}

std::string DescribeFaults(std::uint32_t faults) {
  std::string text;
  for (int i = 1; i <= kNumFaults; ++i) {
    const auto fault = static_cast<Fault>(i);
    if ((faults & FaultBit(fault)) == 0) continue;
    if (!text.empty()) text += ", ";
    text += ToString(fault);
  }
  return text.empty() ? "none" : text;
}

void ValidateSafetyConfig(const SafetyConfig& config) {
  auto refuse = [](const char* field, double value, const char* range) {
    throw std::invalid_argument(std::string("daemon.safety.") + field + " = " + Number(value) +
                                " is out of range: " + range);
  };
  if (config.timeout_cycles < 1) refuse("timeout_cycles", config.timeout_cycles, ">= 1");
  if (!(config.position_margin_rad >= 0.0 && std::isfinite(config.position_margin_rad))) {
    refuse("position_margin_rad", config.position_margin_rad, ">= 0 rad");
  }
  if (!(config.velocity_fault_factor > 0.0 && std::isfinite(config.velocity_fault_factor))) {
    refuse("velocity_fault_factor", config.velocity_fault_factor, "> 0");
  }
  if (!(config.torque_fault_factor > 0.0 && std::isfinite(config.torque_fault_factor))) {
    refuse("torque_fault_factor", config.torque_fault_factor, "> 0");
  }
}

hal::RobotCommand DampingCommand(double kd) {
  hal::RobotCommand command;
  for (auto& joint : command.joints) {
    joint = hal::JointCommand{};
    joint.mode = hal::CommandMode::kDamping;
    joint.kd = kd;
  }
  return command;
}

SafetySupervisor::SafetySupervisor(const config::RobotConfig& robot, const SafetyConfig& config,
                                   double damping_kd)
    : config_(config), damping_(DampingCommand(damping_kd)) {
  ValidateSafetyConfig(config);
  if (!(damping_kd > 0.0 && std::isfinite(damping_kd))) {
    throw std::invalid_argument("stand_up.damping_kd = " + Number(damping_kd) +
                                " is out of range: > 0 N m s/rad");
  }
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const auto& joint = robot.joints[static_cast<std::size_t>(j)];
    if (!(std::isfinite(joint.lower) && std::isfinite(joint.upper) && joint.lower < joint.upper)) {
      throw std::invalid_argument(JointField(robot, j) + ": lower = " + Number(joint.lower) +
                                  ", upper = " + Number(joint.upper) +
                                  ": need finite limits with lower < upper (rad)");
    }
    if (!(joint.velocity_limit > 0.0 && std::isfinite(joint.velocity_limit))) {
      throw std::invalid_argument(JointField(robot, j) + ": velocity_limit = " +
                                  Number(joint.velocity_limit) + " is out of range: > 0 rad/s");
    }
    if (!(joint.torque_limit > 0.0 && std::isfinite(joint.torque_limit))) {
      throw std::invalid_argument(JointField(robot, j) + ": torque_limit = " +
                                  Number(joint.torque_limit) + " is out of range: > 0 N m");
    }
    limits_[static_cast<std::size_t>(j)] = {joint.lower, joint.upper, joint.velocity_limit,
                                            joint.torque_limit};
  }
}

void SafetySupervisor::Latch(std::uint32_t active, Fault first, int first_joint) {
  if (active == 0) return;
  if (status_.faults == 0) {
    status_.reason = first;
    status_.reason_joint = first_joint;
  }
  status_.faults |= active;
  status_.damping = true;
}

const SafetyStatus& SafetySupervisor::Check(const hal::RobotState& state,
                                            hal::CycleStatus read_status,
                                            hal::CycleStatus last_write_status,
                                            const SafetyRequests& requests) {
  std::uint32_t active = 0;
  Fault first = Fault::kNone;
  int first_joint = -1;
  auto flag = [&](Fault fault, int joint) {
    if (first == Fault::kNone) {
      first = fault;
      first_joint = joint;
    }
    active |= FaultBit(fault);
  };
  const int timeout = config_.timeout_cycles;

  if (requests.estop) flag(Fault::kEStop, -1);
  read_error_cycles_ = read_status == hal::CycleStatus::kError ? read_error_cycles_ + 1 : 0;
  if (read_error_cycles_ >= timeout) flag(Fault::kReadError, -1);
  write_error_cycles_ =
      last_write_status == hal::CycleStatus::kError ? write_error_cycles_ + 1 : 0;
  if (write_error_cycles_ >= timeout) flag(Fault::kWriteError, -1);

  // A failed Read delivers nothing to judge: only its own counter runs.
  if (read_status != hal::CycleStatus::kError) {
    stale_cycles_ = have_stamp_ && state.stamp <= last_stamp_ ? stale_cycles_ + 1 : 0;
    last_stamp_ = std::max(last_stamp_, state.stamp);
    have_stamp_ = true;
    if (stale_cycles_ >= timeout) flag(Fault::kStaleState, -1);

    imu_invalid_cycles_ = state.imu.valid ? 0 : imu_invalid_cycles_ + 1;
    if (config_.require_imu && imu_invalid_cycles_ >= timeout) flag(Fault::kImuTimeout, -1);

    for (int j = 0; j < hal::kNumJoints; ++j) {
      const auto& joint = state.joints[static_cast<std::size_t>(j)];
      const Limits& limit = limits_[static_cast<std::size_t>(j)];
      int& silent = silent_cycles_[static_cast<std::size_t>(j)];
      const bool reported = (joint.faults & kSilentFlags) == 0 && std::isfinite(joint.position) &&
                            std::isfinite(joint.velocity);
      silent = reported ? 0 : silent + 1;
      if (silent >= timeout) flag(Fault::kJointNotReporting, j);
      if ((joint.faults & kMotorFaultFlags) != 0) flag(Fault::kMotorFault, j);
      const double margin = config_.position_margin_rad;
      if (joint.position < limit.lower - margin || joint.position > limit.upper + margin) {
        flag(Fault::kPositionLimit, j);  // false for NaN: a missing value is judged above
      }
      if (std::abs(joint.velocity) > limit.velocity * config_.velocity_fault_factor) {
        flag(Fault::kVelocityLimit, j);
      }
      if (std::abs(joint.torque) > limit.torque * config_.torque_fault_factor) {
        flag(Fault::kTorqueLimit, j);
      }
    }
  }

  if (requests.reset) status_ = SafetyStatus{};
  Latch(active, first, first_joint);
  return status_;
}

const SafetyStatus& SafetySupervisor::Filter(hal::RobotCommand* command) {
  status_.clamped_joints = 0;
  for (int j = 0; j < hal::kNumJoints && !status_.damping; ++j) {
    const auto& c = command->joints[static_cast<std::size_t>(j)];
    const bool finite = std::isfinite(c.position) && std::isfinite(c.velocity) &&
                        std::isfinite(c.kp) && std::isfinite(c.kd) && std::isfinite(c.torque);
    const bool known_mode = c.mode <= hal::CommandMode::kPd;
    if (!finite || !known_mode || c.kp < 0.0 || c.kd < 0.0) {
      Latch(FaultBit(Fault::kBadCommand), Fault::kBadCommand, j);
    }
  }
  if (status_.damping) {
    const auto stamp = command->stamp;
    *command = damping_;
    command->stamp = stamp;
    return status_;
  }
  for (int j = 0; j < hal::kNumJoints; ++j) {
    auto& c = command->joints[static_cast<std::size_t>(j)];
    const Limits& limit = limits_[static_cast<std::size_t>(j)];
    bool clamped = false;
    if (c.mode == hal::CommandMode::kTorque || c.mode == hal::CommandMode::kPd) {
      clamped |= Clamp(c.torque, -limit.torque, limit.torque);
    }
    if (c.mode == hal::CommandMode::kPd) {
      clamped |= Clamp(c.position, limit.lower, limit.upper);
      clamped |= Clamp(c.velocity, -limit.velocity, limit.velocity);
    }
    if (clamped) status_.clamped_joints |= 1u << j;
  }
  return status_;
}

}  // namespace surefoot::daemon
