#pragma once
// Test doubles for the daemon's tests: the project's robot configuration, and a hal::Hardware whose 12 joints are unit rotors (inertia and viscous friction) driven by
// the motor laws of hal::CommandMode, with faults that a test can inject from any thread.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "config/controller_config.h"
#include "config/robot_config.h"
#include "daemon/daemon_config.h"
#include "daemon/stand_up_controller.h"
#include "hal/hardware.h"

namespace surefoot::daemon::testing {

/// The project's config/robot.yaml (the Aliengo: SDK joint limits, stance (0, 0.67, -1.3)).
config::RobotConfig TestRobotConfig();
/// A daemon config for tests: no memory locking, no pinning, no SCHED_FIFO, no state segment.
DaemonConfig TestDaemonConfig();
/// Short stand-up (0.4 s) for tests.
config::ControllerConfig TestControllerConfig();

/// A lying pose (inside the limits, away from the stance).
JointArray LyingPose();

/// An identity. Each Read advances the fake's own clock by `step` and integrates the joints
/// under the last command at 1 kHz. Read/Write allocate nothing and take no lock (a stall spins
/// on an atomic with 1 ms sleeps).
class FakeHardware final : public hal::Hardware {
 public:
  explicit FakeHardware(const JointArray& initial_pose,
                        std::chrono::nanoseconds step = std::chrono::milliseconds(4));

  hal::TransitionStatus Init() override;
  hal::TransitionStatus Configure() override;
  hal::TransitionStatus Activate() override;
  hal::TransitionStatus Deactivate() override;
  hal::CycleStatus Read(hal::RobotState* state) override;
  hal::CycleStatus Write(const hal::RobotCommand& command) override;
  hal::Lifecycle lifecycle() const override { return lifecycle_.load(); }
  std::string last_error() const override { return last_error_; }

  // Fault injection, from any thread.
  void SetSilentJoints(std::uint32_t mask) { silent_joints_.store(mask); }
  void SetMotorFault(int joint, std::uint32_t flags) {
    motor_fault_joint_.store(joint);
    motor_fault_flags_.store(flags);
  }
  void SetReadError(bool error) { read_error_.store(error); }
  void SetWriteError(bool error) { write_error_.store(error); }
  void SetImuValid(bool valid) { imu_valid_.store(valid); }
  void SetStall(bool stall) { stall_.store(stall); }
  void SetFrozenStamp(bool frozen) { frozen_stamp_.store(frozen); }
  /// Makes the named transition fail with `error` as last_error().
  void FailTransition(std::string transition, std::string error) {
    fail_transition_ = std::move(transition);
    fail_error_ = std::move(error);
  }

  // Observation: from the thread that drives Read/Write, or after it stopped.
  double position(int joint) const { return q_[static_cast<std::size_t>(joint)]; }
  const hal::RobotCommand& last_command() const { return command_; }
  std::uint64_t reads() const { return reads_.load(); }
  int deactivations() const { return deactivations_.load(); }

 private:
  hal::TransitionStatus Transition(const char* name, hal::Lifecycle from, hal::Lifecycle to);
  void Integrate();

  std::chrono::nanoseconds step_;
  std::chrono::nanoseconds now_{0};
  JointArray q_;
  JointArray v_{};
  JointArray tau_{};
  hal::RobotCommand command_;
  std::atomic<hal::Lifecycle> lifecycle_{hal::Lifecycle::kUnconfigured};
  std::string last_error_;
  std::string fail_transition_;
  std::string fail_error_;
  std::atomic<std::uint32_t> silent_joints_{0};
  std::atomic<int> motor_fault_joint_{-1};
  std::atomic<std::uint32_t> motor_fault_flags_{0};
  std::atomic<bool> read_error_{false};
  std::atomic<bool> write_error_{false};
  std::atomic<bool> imu_valid_{true};
  std::atomic<bool> stall_{false};
  std::atomic<bool> frozen_stamp_{false};
  std::atomic<std::uint64_t> reads_{0};
  std::atomic<int> deactivations_{0};
};

}  // namespace surefoot::daemon::testing
