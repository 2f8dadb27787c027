#pragma once
/// @file
/// The daemon's own settings (threads, memory locking, safety thresholds, shutdown pose, state
/// segment): a value that surefootd fills from its command line (systemd/surefootd.env documents
/// the options). The robot and the controller come from config::RobotConfig and
/// config::ControllerConfig.

#include <array>
#include <chrono>
#include <cstddef>
#include <string>

#include "daemon/rt_thread.h"
#include "daemon/safety_supervisor.h"
#include "daemon/stand_up_controller.h"

namespace surefoot::daemon {

struct DaemonConfig {
  ThreadConfig rt{80, 1};          ///< the 250 Hz loop: highest priority, its own CPU
  ThreadConfig mpc{60, 0};         ///< the 100 Hz planning loop, on the other CPU
  ThreadConfig supervisor{0, -1};  ///< the supervisor loop: ordinary scheduling
  double supervisor_rate_hz = 50.0;  ///< (0, 1000]
  bool lock_memory = true;           ///< mlockall at start-up
  std::size_t stack_prefault_bytes = 256 * 1024;  ///< per real-time thread, <= 1 MiB

  SafetyConfig safety;

  bool stand_on_start = true;  ///< stand up once activated (until DDS commands exist)
  /// Once the stand-up ends, hand the robot to the WBC (ControlMode::kBalancing) instead of
  /// holding the stance in joint space; surefootd's default (--no-balance: hold in joint space).
  bool balance_after_stand_up = false;
  /// Where the controlled sit-down goes before damping: crouched with the feet under the hips
  /// (trunk about 0.16 m above flat ground), inside the SDK's joint limits
  /// (docs/aliengo-parameters.md §5). Order FR, FL, RR, RL x (hip, thigh, calf), rad.
  JointArray sit_pose{0.0, 1.2, -2.6, 0.0, 1.2, -2.6, 0.0, 1.2, -2.6, 0.0, 1.2, -2.6};
  std::chrono::nanoseconds sit_down_duration = std::chrono::seconds(2);  ///< > 0
  std::string state_segment = "/surefoot-state";  ///< POSIX shm name; "" = no segment
  /// Walking: the oldest MPC solution the WBC still tracks, (0, 2 s]; and how long the first
  /// solution of a walk may take, (0, 10 s]. Past either, the WBC stands (RtCycle).
  std::chrono::nanoseconds mpc_max_age = std::chrono::milliseconds(200);
  std::chrono::nanoseconds mpc_first_solution_timeout = std::chrono::seconds(1);
};

/// Throws std::invalid_argument naming the field ("daemon.supervisor_rate_hz"), the value and the
/// allowed range.
void ValidateDaemonConfig(const DaemonConfig& config);

}  // namespace surefoot::daemon
