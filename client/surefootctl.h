#pragma once
/// @file
/// surefootctl, the operator's DDS client of surefootd (library surefoot::client; the program
/// is client/surefootctl_main.cc): the command line, and running one command against the
/// daemon of one robot. `surefootctl --help` documents the commands and the exit codes.

#include <array>
#include <atomic>
#include <ostream>
#include <stdexcept>
#include <string>

namespace surefoot::client {

/// Exit codes scripts can rely on.
enum ExitCode : int {
  kExitOk = 0,          ///< accepted; walk ended by this client's stop or at its target; status/watch done
  kExitRefused = 1,     ///< surefootd refused the command (the reason is printed)
  kExitUsage = 2,       ///< bad command line
  kExitTimeout = 3,     ///< no surefootd answered for the robot within --timeout
  kExitDdsError = 4,    ///< DDS could not start (configuration, security files, permissions)
  kExitWalkEnded = 5,   ///< the walk ended without this client (fault, e-stop, another operator)
};

/// A bad command line: what() says what and why.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// What the command line asks for: a value.
struct Options {
  std::string command;            ///< stand, damp, walk, stop, return-safe, estop, reset, status, watch, top
  std::string robot = "aliengo";  ///< --robot (or SUREFOOT_ROBOT)
  double timeout_s = 3.0;         ///< --timeout, > 0
  bool json = false;              ///< --json
  double lease_s = 0.5;           ///< --lease, (0, 10]
  int domain = -1;                ///< --domain, -1: the configured default
  // walk
  bool probe = true;              ///< --no-probe clears it
  bool use_map = true;            ///< --blind clears it (--map: the default, said aloud)
  bool has_target = false;        ///< --target given
  std::array<double, 2> direction{1.0, 0.0};  ///< --dir X,Y (in B)
  std::array<double, 2> target{0.0, 0.0};     ///< --target X,Y (m in W)
  double speed = 0.025;           ///< --speed, m/s
  double yaw_rate = 0.0;          ///< --yaw-rate, rad/s
  // watch, top
  double rate_hz = 2.0;           ///< --rate, lines (frames) per second, (0, 1000]; top: 5 by default
  bool rate_given = false;
  int count = 0;                  ///< --count, lines (frames) before exiting (0: until Ctrl-C)
  std::string segment = "/surefoot-state";  ///< top: --segment, the POSIX shm name
  bool help = false;
};

/// The text of `surefootctl --help`.
std::string Usage();

/// Parses argv[1..argc). Numbers are taken as written (NaN included): the daemon validates them.
/// Throws UsageError naming the option and the bad value.
Options ParseArguments(int argc, const char* const* argv);

/// Runs `options.command`; prints results on `out` (one JSON object per line with --json) and
/// problems on `err`. `interrupted` (set by SIGINT/SIGTERM) ends walk and watch. Returns an
/// ExitCode.
int Run(const Options& options, std::ostream& out, std::ostream& err,
        const std::atomic<bool>& interrupted);

}  // namespace surefoot::client
