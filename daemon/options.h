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
  std::filesystem::path config_dir = "config";  ///< holds robot.yaml and controller.yaml
  DaemonConfig daemon;
  bool help = false;
};

/// The usage text of `surefootd --help`.
std::string Usage();

/// Parses argv[1..argc). Throws std::invalid_argument naming the flag and the bad value (or the
/// unknown flag), and validates the resulting DaemonConfig (ValidateDaemonConfig).
Options ParseOptions(int argc, const char* const* argv);

}  // namespace surefoot::daemon
