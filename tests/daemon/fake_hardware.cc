#include "tests/daemon/fake_hardware.h"

#include <time.h>

#include <algorithm>
#include <cmath>

#include "config/config_loader.h"

namespace surefoot::daemon::testing {
namespace {

constexpr double kInertia = 0.05;   // kg m^2, joint side
constexpr double kFriction = 0.5;   // N m s/rad
constexpr double kMaxTorque = 60.0; // N m, the fake motor's own saturation
constexpr std::chrono::milliseconds kSubstep{1};

}  // namespace

config::RobotConfig TestRobotConfig() {
  return config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
}

DaemonConfig TestDaemonConfig() {
  DaemonConfig config;
  config.rt = {0, -1};
  config.mpc = {0, -1};
  config.supervisor = {0, -1};
  config.lock_memory = false;
  config.state_segment.clear();
  config.sit_down_duration = std::chrono::milliseconds(400);
  return config;
}

config::ControllerConfig TestControllerConfig() {
  // The shipped file (the MPC, WBC and estimator figures a daemon needs), with a short stand-up.
  config::ControllerConfig controller =
      config::LoadControllerConfig(SUREFOOT_SOURCE_DIR "/config/controller.yaml");
  controller.stand_up.duration_s = 0.4;
  return controller;
}

JointArray LyingPose() {
  JointArray pose;
  for (int leg = 0; leg < 4; ++leg) {
    pose[static_cast<std::size_t>(3 * leg)] = 0.1;
    pose[static_cast<std::size_t>(3 * leg + 1)] = 1.1;
    pose[static_cast<std::size_t>(3 * leg + 2)] = -2.5;
  }
  return pose;
}

FakeHardware::FakeHardware(const JointArray& initial_pose, std::chrono::nanoseconds step)
    : step_(step), q_(initial_pose) {}

hal::TransitionStatus FakeHardware::Transition(const char* name, hal::Lifecycle from,
                                               hal::Lifecycle to) {
  if (fail_transition_ == name) {
    last_error_ = fail_error_;
    return hal::TransitionStatus::kError;
  }
  if (lifecycle_.load() != from) {
    last_error_ = std::string(name) + " from the wrong state";
    return hal::TransitionStatus::kError;
  }
  lifecycle_.store(to);
  return hal::TransitionStatus::kOk;
}

hal::TransitionStatus FakeHardware::Init() {
  return Transition("init", hal::Lifecycle::kUnconfigured, hal::Lifecycle::kUnconfigured);
}
hal::TransitionStatus FakeHardware::Configure() {
  return Transition("configure", hal::Lifecycle::kUnconfigured, hal::Lifecycle::kInactive);
}
hal::TransitionStatus FakeHardware::Activate() {
  command_ = hal::RobotCommand{};
  for (std::size_t j = 0; j < q_.size(); ++j) {  // command := measured state
    command_.joints[j].mode = hal::CommandMode::kPd;
    command_.joints[j].position = q_[j];
    command_.joints[j].kp = 20.0;
    command_.joints[j].kd = 1.0;
  }
  return Transition("activate", hal::Lifecycle::kInactive, hal::Lifecycle::kActive);
}
hal::TransitionStatus FakeHardware::Deactivate() {
  ++deactivations_;
  return Transition("deactivate", hal::Lifecycle::kActive, hal::Lifecycle::kInactive);
}

void FakeHardware::Integrate() {
  for (std::size_t j = 0; j < q_.size(); ++j) {
    const hal::JointCommand& c = command_.joints[j];
    double tau = 0.0;
    switch (c.mode) {
      case hal::CommandMode::kOff: break;
      case hal::CommandMode::kDamping: tau = -c.kd * v_[j]; break;
      case hal::CommandMode::kTorque: tau = c.torque; break;
      case hal::CommandMode::kPd:
        tau = c.kp * (c.position - q_[j]) + c.kd * (c.velocity - v_[j]) + c.torque;
        break;
    }
    tau_[j] = std::clamp(tau, -kMaxTorque, kMaxTorque);
    const double dt = std::chrono::duration<double>(kSubstep).count();
    v_[j] += dt * (tau_[j] - kFriction * v_[j]) / kInertia;
    q_[j] += dt * v_[j];
  }
}

hal::CycleStatus FakeHardware::Read(hal::RobotState* state) {
  while (stall_.load()) {
    const timespec pause{0, 1000000};
    nanosleep(&pause, nullptr);
  }
  reads_.fetch_add(1);
  for (auto t = std::chrono::nanoseconds::zero(); t < step_; t += kSubstep) Integrate();
  if (!frozen_stamp_.load()) now_ += step_;
  if (read_error_.load()) return hal::CycleStatus::kError;

  state->stamp = now_;
  const std::uint32_t silent = silent_joints_.load();
  for (std::size_t j = 0; j < q_.size(); ++j) {
    hal::JointState& joint = state->joints[j];
    if ((silent & (1u << j)) != 0) {
      joint = hal::JointState{};
      joint.faults = hal::kNotReporting;
      continue;
    }
    joint.position = q_[j];
    joint.velocity = v_[j];
    joint.torque = tau_[j];
    joint.temperature = 30.0;
    joint.faults = motor_fault_joint_.load() == static_cast<int>(j) ? motor_fault_flags_.load()
                                                                    : hal::kJointOk;
  }
  state->imu = hal::ImuState{};
  state->imu.valid = imu_valid_.load();
  if (state->imu.valid) {
    state->imu.gyro_B = {0.0, 0.0, 0.0};
    state->imu.accel_B = {0.0, 0.0, 9.81};
  }
  return silent != 0 ? hal::CycleStatus::kDegraded : hal::CycleStatus::kOk;
}

hal::CycleStatus FakeHardware::Write(const hal::RobotCommand& command) {
  if (lifecycle_.load() != hal::Lifecycle::kActive || write_error_.load()) {
    return hal::CycleStatus::kError;
  }
  command_ = command;
  return hal::CycleStatus::kOk;
}

}  // namespace surefoot::daemon::testing
