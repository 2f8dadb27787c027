#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string_view>

#include "client/surefootctl.h"

namespace surefoot::client {
namespace {

constexpr double kMinLease_s = 0.05;
// surefootd's default (dds::kDefaultMaxOperatorLease, idl/dds_topics.h).
constexpr double kMaxLease_s = 1.0;

const std::set<std::string_view> kCommands = {"stand", "damp",  "walk",   "stop",  "return-safe",
                                              "estop", "reset", "status", "watch", "top"};

double ParseNumber(std::string_view option, std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw UsageError(std::string(option) + " " + std::string(text) + ": not a number");
  }
  return value;
}

std::array<double, 2> ParsePair(std::string_view option, std::string_view text) {
  const std::size_t comma = text.find(',');
  if (comma == std::string_view::npos) {
    throw UsageError(std::string(option) + " " + std::string(text) + ": expected X,Y");
  }
  return {ParseNumber(option, text.substr(0, comma)), ParseNumber(option, text.substr(comma + 1))};
}

int ParseInteger(std::string_view option, std::string_view text, int lower, int upper) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < lower || value > upper) {
    throw UsageError(std::string(option) + " " + std::string(text) + ": expected an integer in [" +
                     std::to_string(lower) + ", " + std::to_string(upper) + "]");
  }
  return value;
}

// A positive finite number no larger than `upper`.
double ParsePositive(std::string_view option, std::string_view text, double upper) {
  const double value = ParseNumber(option, text);
  if (!(std::isfinite(value) && value > 0.0 && value <= upper)) {
    throw UsageError(std::string(option) + " " + std::string(text) + ": expected a number in (0, " +
                     std::to_string(static_cast<int>(upper)) + "]");
  }
  return value;
}

}  // namespace

std::string Usage() {
  return R"(usage: surefootctl [OPTIONS] COMMAND [ARGUMENTS]

Commands surefootd, the Surefoot controller daemon of one robot, over DDS.

Commands (each gets surefootd's reply: accepted, or refused and why):
  stand          stand up to the nominal stance (or hold it)
  damp           sit down, then damp the joints
  walk           walk; stays in the foreground as the operator's dead-man switch:
                 Ctrl-C stops the robot, and so does losing this client (exit, crash,
                 network, or a freeze longer than --lease)
      --dir X,Y      direction in the base frame (x forward, y left), default 1,0
      --target X,Y   walk to (X, Y) m in the odometry frame instead, then stand
      --speed V      m/s, default 0.025 (the crawl's pace, its fastest; with --no-probe a
                     slower speed takes shorter steps; the probing walk paces itself and
                     takes only the default; surefootd replies the range it can walk at)
      --yaw-rate W   rad/s, default 0
      --no-probe     do not probe footholds (the MPC-only baseline)
      --blind        do not use the elevation map
  stop           finish the stride and stand
  return-safe    walk back over the remembered safe footholds
  estop          damp at once; latched until reset
  reset          clear latched faults whose cause is gone
  status         print the robot's state (one telemetry sample)
  watch          print telemetry, events and probe reports until Ctrl-C
      --rate HZ      telemetry lines per second, default 2
      --count N      exit after N telemetry lines
  top            the rt loop's full state from surefootd's shared-memory segment (same
                 machine, no DDS), redrawn until Ctrl-C
      --segment NAME the segment, default /surefoot-state (surefootd --state-segment)
      --rate HZ      frames per second, default 5
      --count N      exit after N frames

Options:
  --robot NAME   the robot (its DDS partition); default $SUREFOOT_ROBOT, else aliengo
  --timeout S    seconds to wait for surefootd, default 3
  --json         machine-readable output: one JSON object per line
  --lease S      liveliness lease offered to surefootd, in [0.05, 1] s, default 0.5 s
                 (surefootd matches leases up to 1 s)
  --domain N     DDS domain id, default the configured one (0)
  -h, --help     this text

Exit codes:
  0  accepted (walk: ended by this client's stop, or at its target; status, watch: done)
  1  refused by surefootd (the reason is printed)
  2  usage error
  3  timeout: no surefootd answered for the robot within --timeout (top: no segment)
  4  DDS error: configuration, security files or permissions (see the message)
  5  the walk ended without this client: a fault, an e-stop, or another operator

Environment:
  CYCLONEDDS_URI   Cyclone DDS configuration; when unset, loopback only (the project's
                   config/dds/cyclonedds-loopback.xml). With DDS Security add
                   config/dds/cyclonedds-security.xml and set SUREFOOT_DDS_PKI and
                   SUREFOOT_DDS_IDENTITY (docs/dds-security.md).
  SUREFOOT_ROBOT   default for --robot
)";
}

Options ParseArguments(int argc, const char* const* argv) {
  Options options;
  if (const char* robot = std::getenv("SUREFOOT_ROBOT"); robot != nullptr && robot[0] != '\0') {
    options.robot = robot;
  }
  bool have_dir = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&]() -> std::string_view {
      if (i + 1 >= argc) throw UsageError(std::string(arg) + ": needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      options.help = true;
    } else if (arg == "--json") {
      options.json = true;
    } else if (arg == "--robot") {
      options.robot = value();
    } else if (arg == "--timeout") {
      options.timeout_s = ParsePositive(arg, value(), 3600.0);
    } else if (arg == "--lease") {
      // What surefootd's command reader matches (dds::kDefaultMaxOperatorLease), and no less
      // than the walk loop can assert (a quarter of the lease, every 5 ms or so).
      options.lease_s = ParseNumber(arg, value());
      if (!(options.lease_s >= kMinLease_s && options.lease_s <= kMaxLease_s)) {
        throw UsageError("--lease " + std::to_string(options.lease_s) +
                         ": out of range [0.05, 1] s (surefootd matches operators whose lease "
                         "is at most 1 s)");
      }
    } else if (arg == "--domain") {
      options.domain = ParseInteger(arg, value(), 0, 232);
    } else if (arg == "--dir") {
      options.direction = ParsePair(arg, value());
      have_dir = true;
    } else if (arg == "--target") {
      options.target = ParsePair(arg, value());
      options.has_target = true;
    } else if (arg == "--speed") {
      options.speed = ParseNumber(arg, value());
    } else if (arg == "--yaw-rate") {
      options.yaw_rate = ParseNumber(arg, value());
    } else if (arg == "--no-probe") {
      options.probe = false;
    } else if (arg == "--blind") {
      options.use_map = false;
    } else if (arg == "--rate") {
      options.rate_hz = ParsePositive(arg, value(), 1000.0);
      options.rate_given = true;
    } else if (arg == "--segment") {
      options.segment = value();
    } else if (arg == "--count") {
      options.count = ParseInteger(arg, value(), 0, 1'000'000'000);
    } else if (arg.starts_with("-")) {
      throw UsageError("unknown option " + std::string(arg));
    } else if (options.command.empty()) {
      if (kCommands.count(arg) == 0) throw UsageError("unknown command " + std::string(arg));
      options.command = arg;
    } else {
      throw UsageError("unexpected argument " + std::string(arg) + " after " + options.command);
    }
  }
  if (options.help) return options;
  if (options.command.empty()) throw UsageError("no command given");
  if (have_dir && options.has_target) throw UsageError("--dir and --target exclude each other");
  if (options.command == "top" && !options.rate_given) options.rate_hz = 5.0;
  return options;
}

}  // namespace surefoot::client
