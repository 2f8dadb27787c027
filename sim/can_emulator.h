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
/// The IMU sends a sample (hal/can/README.md) every 2 ms of simulated time on its bus. Frames to
/// unknown ids are ignored, as a real bus's other nodes would.
///
/// Faults on request: one bus silent (it receives and executes, but sends nothing), and a share of
/// replies and IMU frames dropped at random (seeded).

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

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
  double dropped_sim_time_s = 0.0;   ///< backlog dropped where physics could not keep up
  double trunk_height_m = 0.0;       ///< ground truth at the end: trunk origin above z = 0
  double trunk_tilt_deg = 0.0;       ///< and its z axis from the vertical
};

/// Runs until `stop` becomes true. Each change of `toggles` (a count of SIGUSR1) toggles the silent
/// bus. Prints "surefoot-sim emulate: ready" on `log` once the sockets are open and the world built.
/// Throws std::runtime_error (or config::ConfigError, std::system_error for a socket) when the
/// configuration, the scenario or a bus cannot be used.
EmulatorCounters RunEmulator(const EmulateOptions& options, const std::atomic<bool>& stop,
                             const std::atomic<int>& toggles, std::ostream& log);

}  // namespace surefoot::sim
