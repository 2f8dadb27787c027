#pragma once
/// @file
/// `CanHardware`: hal::Hardware over the robot's SocketCAN buses, speaking the MIT motor protocol
/// (hal/can/mit_protocol.h) to every joint's motor and reading the IMU's frames (hal/can/README.md).
///
/// The bus map, motor ids, directions, zero offsets and motor models come from config::RobotConfig.
/// A joint and its motor are related by (d = direction, N = the motor model's gear_ratio):
///   q = d q_m / N + zero_offset,  qd = d qd_m / N,  tau = d N tau_m,  kp_m = kp / N^2,  kd_m = kd / N^2.
///
/// Cycle semantics: Write sends one command frame per motor; each motor answers each frame with one
/// reply. Read drains every bus, waits for the replies still missing until reply_timeout after the
/// last Write, and counts a reply that has not come as a miss. A joint whose motor missed
/// max_missed_replies successive replies gets kNotReporting (latched until the next Activate), NaN
/// values, and Read returns kError. Frames that are not replies of a known motor or IMU frames
/// (unknown id, bad length, unknown motor id, remote or extended frames) are counted and ignored. An
/// error frame flags the bus's joints kBusError for that cycle; bus-off (latched until the controller
/// reports a restart), error-passive, overflow and tx timeouts make Read return kError.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "config/robot_config.h"
#include "hal/can/imu_protocol.h"
#include "hal/can/mit_protocol.h"
#include "hal/can/socket_can.h"
#include "hal/hardware.h"

namespace surefoot::hal::can {

/// Settings of the CAN backend that are not part of the robot description.
struct CanHardwareOptions {
  /// N m s/rad: kd of kDamping commands that give kd = 0, and of Deactivate's damping command.
  double damping_kd = 1.0;
  /// How long Activate waits for every motor to answer enter-motor-mode.
  std::chrono::milliseconds activate_timeout{200};
  SocketOptions socket{};
};

/// What one bus has seen since Configure. Written by the thread that calls Read/Write.
struct BusCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;  ///< data frames, garbage included
  std::uint64_t replies = 0;          ///< accepted motor replies
  std::uint64_t imu_frames = 0;       ///< accepted IMU frames
  std::uint64_t garbage_frames = 0;   ///< counted and ignored
  std::uint64_t missed_replies = 0;
  std::uint64_t tx_refused = 0;       ///< frames the kernel did not take (full queue, interface down)
  std::uint64_t error_frames = 0;
  std::uint32_t events = kBusEventNone;  ///< every BusEvent seen (OR)
};

/// The CAN hardware: an identity (non-copyable, non-movable).
class CanHardware final : public Hardware {
 public:
  static constexpr int kMaxMotorId = 0xFF;  ///< the reply carries the motor id in one byte

  explicit CanHardware(config::RobotConfig config, CanHardwareOptions options = {});
  ~CanHardware() override;

  /// Validates the bus and motor configuration (no I/O). On kError, last_error() lists every problem,
  /// one per line, each naming the field, its value and the allowed range.
  TransitionStatus Init() override;
  /// Opens one socket per bus that a joint or the IMU uses. Read is allowed from here on.
  TransitionStatus Configure() override;
  /// Sends enter-motor-mode to every motor and waits (activate_timeout) for all replies; then
  /// command := measured state (zero gains at the measured position), sent once. If a motor does not
  /// answer, or a frame cannot be sent, sends exit-motor-mode to all and stays inactive.
  TransitionStatus Activate() override;
  /// Sends one damping command to every motor, then exit-motor-mode.
  TransitionStatus Deactivate() override;

  CycleStatus Read(RobotState* state) override;
  CycleStatus Write(const RobotCommand& command) override;

  Lifecycle lifecycle() const override { return lifecycle_; }
  std::string last_error() const override;

  /// Counters of buses[bus] (zero for a bus not in use). Read them on the Read/Write thread or while
  /// it is stopped.
  const BusCounters& counters(int bus) const;
  /// The last command sent (after Activate: the measured state with zero gains).
  const RobotCommand& last_command() const { return last_command_; }
  /// Successive misses of joint j's replies.
  int missed_replies(int joint) const { return missed_[joint]; }

 private:
  struct Bus;
  enum class RtProblem : int { kNone = 0, kNotActive, kNotReporting, kBusError, kMotorFault, kIo };

  std::string CheckConfig() const;
  void Drain();
  void DrainBus(Bus& bus);
  void HandleFrame(Bus& bus, const CanFrame& frame);
  /// Drains until `done()` or the deadline, polling every bus's socket.
  template <typename Done>
  void WaitFor(std::chrono::steady_clock::time_point deadline, Done done);
  /// Sends `special` to every motor; returns the buses that refused frames ("" if none).
  std::string SendSpecialToAll(SpecialCommand special);
  MotorCommand ToMotor(int joint, const JointCommand& command) const;
  void ReportRt(RtProblem problem, int joint, int bus) noexcept;

  config::RobotConfig config_;
  CanHardwareOptions options_;
  Lifecycle lifecycle_ = Lifecycle::kUnconfigured;
  bool initialized_ = false;
  std::string transition_error_;
  std::atomic<int> rt_problem_{0};
  std::atomic<int> rt_joint_{-1};
  std::atomic<int> rt_bus_{-1};

  std::vector<std::unique_ptr<Bus>> buses_;     // in use, set up by Configure
  std::array<Bus*, config::kMaxBuses> bus_of_index_{};  // config bus index -> Bus, or nullptr
  Bus* imu_bus_ = nullptr;
  ImuAssembler imu_;
  ImuState imu_state_{};
  int imu_age_ = 0;  // Reads since the last complete IMU sample

  RobotState state_{};
  RobotCommand last_command_{};
  std::array<bool, kNumJoints> awaiting_{};       // a reply to the last frame is still due
  std::array<bool, kNumJoints> fresh_{};          // a reply came since it was last cleared
  std::array<int, kNumJoints> missed_{};
  std::array<bool, kNumJoints> not_reporting_{};  // latched until Activate
  std::array<std::uint32_t, kNumJoints> motor_faults_{};
  std::chrono::steady_clock::time_point reply_deadline_{};
  std::array<CanFrame, 64> rx_{};
  BusCounters no_counters_{};
};

}  // namespace surefoot::hal::can
