#pragma once
/// @file
/// surefootd's command line.

#include <filesystem>
#include <string>

#include "daemon/daemon_config.h"

namespace surefoot::daemon {

/// What the command line asks for: a value.
struct Options {
  std::string hal = "sim";                    ///< "sim" or "can"
  std::filesystem::path config_dir = "config";  ///< holds robot.yaml, controller.yaml, sim.yaml
  /// --hal sim: the world (config/scenarios/*.yaml); the robot starts crouched at its start pose.
  std::filesystem::path scenario = "config/scenarios/flat.yaml";
  /// The robot's name, its DDS partition: --robot, else $SUREFOOT_ROBOT, else "aliengo"
  /// (checked when the bridge starts: dds::ValidateRobotName).
  std::string robot = "aliengo";
  double telemetry_rate_hz = 50.0;  ///< --telemetry-rate; (0, 1000] (checked by the bridge)
  /// --map-source: where the controller's elevation maps come from: "sim" (the in-process
  /// world's ray caster, --hal sim only), "dds" (topic surefoot_elevation_map, checked by
  /// daemon/map_intake.h) or "none". Default: sim with --hal sim, dds with --hal can.
  std::string map_source;
  /// stand_on_start is false: the robot stands when an operator commands it (--stand: at once).
  DaemonConfig daemon;
  bool help = false;
};

/// The usage text of `surefootd --help`.
std::string Usage();

/// Parses argv[1..argc) (and reads SUREFOOT_ROBOT). Throws std::invalid_argument naming the flag and the bad value (or the
/// unknown flag), and validates the resulting DaemonConfig (ValidateDaemonConfig).
Options ParseOptions(int argc, const char* const* argv);

}  // namespace surefoot::daemon
