#pragma once
/// @file
/// The motor-bus emulator (`surefoot-sim emulate`, library surefoot::sim_can): the ODE world paced by
/// the wall clock behind the robot's CAN buses, answering the daemon's frames as the Aliengo's motors
/// and IMU would. Each command frame to a motor of robot.yaml (bus, motor id) is decoded with
/// hal/can's MIT codec, turned into the joint's command (direction, zero offset and gear ratio of
/// robot.yaml undone) and latched into SimHardware, whose motor model executes it as PD at the
/// physics rate (1 kHz) until the next one; the motor answers every frame at once with its measured
/// state (motor side again) in the 8-byte format (temperature, error code 0). Enter-motor-mode
/// enables a motor, exit-motor-mode disables it (no torque), set-zero is acknowledged without effect.
/// The IMU sends a sample (hal/can/README.md) every 2 ms of simulated time on its bus. The physics
/// steps on a thread of its own: the frames are answered at once even where one physics step takes
/// longer than a control cycle. Frames to
/// unknown ids are ignored, as a real bus's other nodes would.
///
/// Faults on request: one bus silent (it receives and executes, but sends nothing), and a share of
/// replies and IMU frames dropped at random (seeded).
///
/// Pacing: the physics steps one step at a time (never more than its own dt) and follows the wall
/// clock where the machine is fast enough. Where it is not (a TCG VM steps ODE several times slower
/// than real time), the simulated time lags the wall clock instead of jumping: the robot stays
/// physical, but a controller on the wall clock moves that much faster for it. The emulator says
/// so: a status line every second (simulated time, real-time factor, ground truth) and a warning
/// the first time the real-time factor falls under kSlowRealTimeFactor.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "config/robot_config.h"
#include "hal/can/can_frame.h"
#include "hal/hardware.h"
#include "model/robot_model.h"

namespace surefoot::sim {

/// What `surefoot-sim emulate` was asked to do: a value.
struct EmulateOptions {
  std::vector<std::string> interfaces;  ///< one per bus of robot.yaml, in its order (--can a,b,...)
  std::filesystem::path scenario = "config/scenarios/flat.yaml";
  std::filesystem::path config_dir = "config";  ///< robot.yaml, sim.yaml
  int silent_bus = -1;              ///< bus index that sends nothing; -1 = none
  bool silent_on_signal = false;    ///< the silent bus answers until SIGUSR1 (each one toggles)
  double drop_share = 0.0;          ///< [0, 1): share of replies and IMU frames dropped
  std::uint64_t seed = 1;           ///< drops, sensor noise, terrain
};

/// Parses the arguments after `emulate`. Throws UsageError (sim/scenario_runner.h) naming the
/// offending argument.
EmulateOptions ParseEmulateArguments(const std::vector<std::string>& args);

/// The motors of robot.yaml behind their buses, without sockets: the emulator's frame handling
/// (decode a command, latch it as the joint's command, encode the reply from the joint's state).
/// A value (copyable).
class EmulatedMotors {
 public:
  /// What a frame was.
  enum class Handled { kCommand, kSpecial, kIgnored };

  /// Throws std::runtime_error for a motor id that does not fit the reply's byte.
  explicit EmulatedMotors(const config::RobotConfig& robot);

  /// Handles `frame` received on bus `bus`: a frame to a motor of that bus is executed (a command
  /// of an enabled motor latched into `command`, a disabled motor's joint set to damping; enter and
  /// exit motor mode enable and disable it) and answered into `*reply` with the joint's state in
  /// `state`. Frames to unknown ids and malformed frames are kIgnored (no reply). Allocates nothing.
  Handled Handle(std::size_t bus, const hal::can::CanFrame& frame, const hal::RobotState& state,
                 hal::RobotCommand* command, hal::can::CanFrame* reply);

 private:
  struct Motor {
    int joint = -1;
    bool enabled = false;
  };
  config::RobotConfig robot_;
  std::vector<std::array<Motor, 256>> motors_;  // per bus, by motor id
};

/// When the physics is due to step: one step of `dt` at a time, following the wall clock with at
/// most `max_backlog` of catching up; further behind, the simulated time lags (the wall time not
/// simulated is counted in behind()), it never jumps. A value.
class WallClockPacer {
 public:
  /// Simulated time `sim_start` is wall-clock time `wall_start`. Precondition: max_backlog > 0.
  WallClockPacer(std::chrono::nanoseconds sim_start, std::chrono::nanoseconds wall_start,
                 std::chrono::nanoseconds max_backlog);
  /// True if a step of `dt` from simulated time `sim` is due at wall-clock time `wall`.
  bool StepDue(std::chrono::nanoseconds sim, std::chrono::nanoseconds dt,
               std::chrono::nanoseconds wall);
  /// Wall-clock time until a step from `sim` is due (zero if it is).
  std::chrono::nanoseconds Until(std::chrono::nanoseconds sim, std::chrono::nanoseconds dt,
                                 std::chrono::nanoseconds wall) const;
  /// Wall-clock time that the physics did not simulate because it could not keep up.
  std::chrono::nanoseconds behind() const { return behind_; }

 private:
  std::chrono::nanoseconds origin_;  // wall-clock time of simulated time zero
  std::chrono::nanoseconds max_backlog_;
  std::chrono::nanoseconds behind_{0};
};

/// The joint pose (rad) the emulated robot is placed in, its feet on the ground, as after
/// power-on: (0, 1.2, -2.6) per leg. With its motors damping it then settles onto its belly, the
/// calves at their stops and the hips splayed (about 0.4 rad outwards).
model::Vector12 PowerOnPose();

/// Under this real-time factor the emulator warns (once) that the physics cannot keep up.
inline constexpr double kSlowRealTimeFactor = 0.9;

/// What the emulator did: a value.
struct EmulatorCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t commands = 0;        ///< motor command frames executed
  std::uint64_t specials = 0;        ///< enter/exit/zero frames
  std::uint64_t ignored = 0;         ///< frames to unknown ids, malformed frames
  std::uint64_t replies_sent = 0;
  std::uint64_t frames_dropped = 0;  ///< by --drop-share
  std::uint64_t frames_silenced = 0; ///< held back on the silent bus
  std::uint64_t imu_samples = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;          ///< since ready
  double behind_s = 0.0;             ///< wall time not simulated (WallClockPacer::behind)
  double real_time_factor = 0.0;     ///< sim_time_s / wall_time_s over the whole run
  double trunk_height_m = 0.0;       ///< ground truth at the end: trunk origin above z = 0
  double trunk_tilt_deg = 0.0;       ///< and its z axis from the vertical
};

/// Runs until `stop` becomes true. Each change of `toggles` (a count of SIGUSR1) toggles the silent
/// bus. Prints "surefoot-sim emulate: ready" on `log` once the sockets are open and the world built,
/// then once a second "surefoot-sim emulate: status: sim T s, real-time factor F, behind B s, trunk
/// at Z m, tilt A deg" (F over the last second; Z and A the ground truth of the trunk).
/// Throws std::runtime_error (or config::ConfigError, std::system_error for a socket) when the
/// configuration, the scenario or a bus cannot be used.
EmulatorCounters RunEmulator(const EmulateOptions& options, const std::atomic<bool>& stop,
                             const std::atomic<int>& toggles, std::ostream& log);

}  // namespace surefoot::sim
