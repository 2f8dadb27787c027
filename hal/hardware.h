#pragma once
/// @file
/// The robot's hardware interface and its lifecycle (as in ros2_control):
///   Init (validate the configuration, no I/O) -> Configure (open buses; Read allowed)
///   -> Activate (enable motors; command := measured state, so nothing jumps)
///   -> Deactivate (damp, then disable) -> Configure/Activate again, or destruction.
/// `Read` and `Write` are the only calls made on the real-time thread: they do not allocate, lock or
/// throw, and report per-cycle problems as a status. Everything else is non-real-time.
/// No simulator or middleware header belongs in hal/.

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace surefoot::hal {

inline constexpr int kNumJoints = 12;  ///< Surefoot order: FR, FL, RR, RL x (hip, thigh, calf)
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Fault flags of one joint's motor (bitwise OR). A value the device did not report is NaN in the
/// state, and kNotReporting here.
enum JointFault : std::uint32_t {
  kJointOk = 0,
  kNotReporting = 1u << 0,     ///< no reply within the cycle (count past the limit -> fault)
  kOverTemperature = 1u << 1,
  kOverCurrent = 1u << 2,
  kOverVoltage = 1u << 3,
  kUnderVoltage = 1u << 4,
  kEncoderFault = 1u << 5,
  kBusError = 1u << 6,         ///< the joint's bus reported an error frame or bus-off
  kOutOfRange = 1u << 7,       ///< a reported value outside the configured range
};

/// Measured state of one joint, in Surefoot's joint frame (directions and zero offsets applied).
struct JointState {
  double position = kNaN;     ///< rad
  double velocity = kNaN;     ///< rad/s
  double torque = kNaN;       ///< measured joint torque, N m
  double temperature = kNaN;  ///< deg C
  std::uint32_t faults = kJointOk;
};

/// IMU sample, in the IMU frame (aligned with the base frame B on the Aliengo).
struct ImuState {
  std::array<double, 4> quaternion_WB{1.0, 0.0, 0.0, 0.0};  ///< (w, x, y, z), orientation of B in W
  std::array<double, 3> gyro_B{kNaN, kNaN, kNaN};           ///< angular velocity, rad/s, in B
  std::array<double, 3> accel_B{kNaN, kNaN, kNaN};          ///< specific force, m/s^2, in B
  bool valid = false;
};

/// Everything one Read delivers: a fixed-size value.
struct RobotState {
  std::chrono::nanoseconds stamp{0};  ///< time of the measurement on the hardware's clock
  std::array<JointState, kNumJoints> joints{};
  ImuState imu{};
};

/// How a motor executes its command.
enum class CommandMode : std::uint8_t {
  kOff = 0,      ///< no torque (motor disabled or zero command)
  kDamping,      ///< tau = -kd * qd, with kd from the command (or the backend's default if 0)
  kTorque,       ///< tau = tau_ff
  kPd,           ///< tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff, run by the motor driver
};

/// Command of one joint: the MIT motor protocol's (q, qd, kp, kd, tau) with a mode.
struct JointCommand {
  CommandMode mode = CommandMode::kOff;
  double position = 0.0;  ///< rad
  double velocity = 0.0;  ///< rad/s
  double kp = 0.0;        ///< N m / rad
  double kd = 0.0;        ///< N m s / rad
  double torque = 0.0;    ///< feed-forward, N m
};

struct RobotCommand {
  std::chrono::nanoseconds stamp{0};
  std::array<JointCommand, kNumJoints> joints{};
};

/// Result of a lifecycle transition.
enum class TransitionStatus : std::uint8_t { kOk = 0, kError };
/// Result of one Read or Write: the cycle went well, partly (some data missing), or the hardware
/// is in fault.
enum class CycleStatus : std::uint8_t { kOk = 0, kDegraded, kError };

enum class Lifecycle : std::uint8_t { kUnconfigured = 0, kInactive, kActive };

std::string_view ToString(CycleStatus status);
std::string_view ToString(Lifecycle state);

/// The robot's hardware: an identity (non-copyable, non-movable).
class Hardware {
 public:
  Hardware() = default;
  Hardware(const Hardware&) = delete;
  Hardware& operator=(const Hardware&) = delete;
  virtual ~Hardware() = default;

  /// Validates the configuration, no I/O. On kError, `last_error()` says what and why.
  virtual TransitionStatus Init() = 0;
  /// Opens buses and devices; Read is allowed from here on.
  virtual TransitionStatus Configure() = 0;
  /// Enables the motors with command := measured state.
  virtual TransitionStatus Activate() = 0;
  /// Damps, then disables the motors.
  virtual TransitionStatus Deactivate() = 0;

  /// Real-time: fills `state` with the latest measurements.
  virtual CycleStatus Read(RobotState* state) = 0;
  /// Real-time: sends `command` to the motors (only when active; otherwise kError).
  virtual CycleStatus Write(const RobotCommand& command) = 0;

  virtual Lifecycle lifecycle() const = 0;
  /// Human-readable reason of the last failed transition or cycle (non-real-time to read).
  virtual std::string last_error() const = 0;
};

}  // namespace surefoot::hal
