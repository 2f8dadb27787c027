#pragma once
/// @file
/// The safety supervisor of the rt loop: checks each cycle's measurements and hal statuses
/// against the joint limits of config::RobotConfig, clamps the controller's command into those
/// limits, and replaces it with the damping command while a fault is latched. A fault latches
/// until a reset request finds its cause gone; an e-stop request latches at once.
///
/// Each cycle the rt loop calls `Check` (after hal Read) and then `Filter` (on the controller's
/// command, before hal Write). Both are real-time: no allocation, no lock, no exception.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "config/robot_config.h"
#include "hal/hardware.h"

namespace surefoot::daemon {

/// Why the supervisor damps. Each fault also has a flag bit (`FaultBit`).
enum class Fault : std::uint8_t {
  kNone = 0,
  kEStop,              ///< an e-stop was requested
  kReadError,          ///< hal Read returned kError for `timeout_cycles` successive cycles
  kWriteError,         ///< hal Write returned kError for `timeout_cycles` successive cycles
  kJointNotReporting,  ///< a joint gave no position/velocity (kNotReporting, kBusError or NaN)
                       ///< for `timeout_cycles` successive cycles
  kStaleState,         ///< the state's stamp did not advance for `timeout_cycles` cycles
  kImuTimeout,         ///< the IMU sample was invalid for `timeout_cycles` cycles
  kMotorFault,         ///< a motor reported a fault (temperature, current, voltage, encoder, range)
  kPositionLimit,      ///< a measured position beyond the limits by more than the margin
  kVelocityLimit,      ///< a measured speed beyond velocity_limit * velocity_fault_factor
  kTorqueLimit,        ///< a measured torque beyond torque_limit * torque_fault_factor
  kBadCommand,         ///< the controller's command held a non-finite value or a negative gain
};
inline constexpr int kNumFaults = static_cast<int>(Fault::kBadCommand);

constexpr std::uint32_t FaultBit(Fault fault) {
  return fault == Fault::kNone ? 0u : 1u << (static_cast<int>(fault) - 1);
}
std::string_view ToString(Fault fault);
/// "e-stop, joint not reporting" for a set of FaultBit flags; "none" for 0. Not real-time.
std::string DescribeFaults(std::uint32_t faults);

/// Thresholds of the supervisor beyond the joint limits themselves: a value.
struct SafetyConfig {
  int timeout_cycles = 3;               ///< successive bad cycles that make a timeout (>= 1)
  double position_margin_rad = 0.1;     ///< tolerated overshoot of a measured position, rad, >= 0
  double velocity_fault_factor = 1.0;   ///< fault above this multiple of velocity_limit, > 0
  double torque_fault_factor = 1.25;    ///< fault above this multiple of torque_limit, > 0
  bool require_imu = true;              ///< an invalid IMU for timeout_cycles is a fault
};

/// Throws std::invalid_argument naming the field ("daemon.safety.timeout_cycles"), the value and
/// the allowed range.
void ValidateSafetyConfig(const SafetyConfig& config);

/// The supervisor's verdict: a value (trivially copyable, published in the state segment).
struct SafetyStatus {
  bool damping = false;             ///< a fault is latched: the command is the damping command
  Fault reason = Fault::kNone;      ///< the fault that latched first
  int reason_joint = -1;            ///< joint of `reason`, where it concerns one joint, else -1
  std::uint32_t faults = 0;         ///< FaultBit of every fault latched since the last reset
  std::uint32_t clamped_joints = 0; ///< bit j: joint j's command was clamped this cycle
};

/// Operator requests seen by the supervisor this cycle.
struct SafetyRequests {
  bool estop = false;
  bool reset = false;
};

/// The damping command: every joint in kDamping with the given kd, nothing else.
hal::RobotCommand DampingCommand(double kd);

/// A value (copyable); holds the successive-cycle counters and the latch.
class SafetySupervisor {
 public:
  /// `damping_kd` (N m s/rad, > 0; config::StandUpConfig::damping_kd) is the damping command's kd.
  /// Throws std::invalid_argument if a joint's limits are unusable (lower >= upper, a velocity
  /// or torque limit <= 0, a non-finite value), naming the joint, or if `config` or `damping_kd`
  /// is invalid.
  SafetySupervisor(const config::RobotConfig& robot, const SafetyConfig& config,
                   double damping_kd);

  /// Real-time. Takes this cycle's hal Read result, the previous cycle's hal Write status and the
  /// operator's requests; latches new faults. A reset clears the latch only of faults whose
  /// cause is gone this cycle. Returns the status (damping or not) that `Filter` will apply.
  const SafetyStatus& Check(const hal::RobotState& state, hal::CycleStatus read_status,
                            hal::CycleStatus last_write_status, const SafetyRequests& requests);

  /// Real-time. Makes `command` safe: the damping command while a fault is latched; otherwise
  /// torques clamped to +-torque_limit, position targets into [lower, upper], velocity targets to
  /// +-velocity_limit. A command with a non-finite value or a negative gain latches kBadCommand
  /// and is replaced by the damping command.
  const SafetyStatus& Filter(hal::RobotCommand* command);

  const SafetyStatus& status() const { return status_; }
  /// The damping command this supervisor applies.
  const hal::RobotCommand& damping_command() const { return damping_; }

 private:
  struct Limits {
    double lower, upper, velocity, torque;
  };
  void Latch(std::uint32_t active, Fault first, int first_joint);

  std::array<Limits, hal::kNumJoints> limits_{};
  SafetyConfig config_;
  SafetyStatus status_;
  hal::RobotCommand damping_;
  std::array<int, hal::kNumJoints> silent_cycles_{};
  int read_error_cycles_ = 0;
  int write_error_cycles_ = 0;
  int stale_cycles_ = 0;
  int imu_invalid_cycles_ = 0;
  bool have_stamp_ = false;
  std::chrono::nanoseconds last_stamp_{0};
};

}  // namespace surefoot::daemon
