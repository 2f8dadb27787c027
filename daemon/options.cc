#include "daemon/options.h"

#include <charconv>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

namespace surefoot::daemon {
namespace {

int ParseInt(std::string_view flag, std::string_view text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw std::invalid_argument(std::string(flag) + " takes an integer, not \"" +
                                std::string(text) + "\"");
  }
  return value;
}

double ParseDouble(std::string_view flag, std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw std::invalid_argument(std::string(flag) + " takes a number, not \"" +
                                std::string(text) + "\"");
  }
  return value;
}

}  // namespace

std::string Usage() {
  return "usage: surefootd [--hal sim|can] [--config DIR] [--scenario FILE] [--rt-priority N]\n"
         "                 [--rt-cpu N] [--mpc-priority N] [--mpc-cpu N] [--state-segment NAME]\n"
         "                 [--robot NAME] [--telemetry-rate HZ] [--map-source sim|dds|none]\n"
         "                 [--sit-down-s S] [--stand]\n"
         "                 [--no-balance] [--no-lock-memory]\n"
         "                 [--help]\n"
         "  --hal sim|can          robot interface: the ODE world in process, paced by the wall\n"
         "                         clock (default), or the CAN motor bus of robot.yaml\n"
         "  --config DIR           folder with robot.yaml, controller.yaml and (--hal sim)\n"
         "                         sim.yaml (default: config)\n"
         "  --scenario FILE        --hal sim: the world to stand in\n"
         "                         (default: config/scenarios/flat.yaml)\n"
         "  --rt-priority N        SCHED_FIFO priority of the rt loop, 1..99, 0 = none (80)\n"
         "  --rt-cpu N             CPU the rt loop is pinned to, -1 = none (1)\n"
         "  --mpc-priority N       SCHED_FIFO priority of the mpc loop (60)\n"
         "  --mpc-cpu N            CPU of the mpc loop (0)\n"
         "  --state-segment NAME   POSIX shared-memory name of the state segment\n"
         "                         (/surefoot-state; \"\" = none)\n"
         "  --robot NAME           the robot's name, its DDS partition (default $SUREFOOT_ROBOT,\n"
         "                         else aliengo)\n"
         "  --telemetry-rate HZ    DDS telemetry samples per second, (0, 1000] (50)\n"
         "  --map-source SRC       the elevation maps of map-aided walks: sim (the simulated\n"
         "                         world's ray caster; default with --hal sim), dds (topic\n"
         "                         surefoot_elevation_map; default with --hal can) or none\n"
         "  --sit-down-s S         duration of the controlled sit-down, s, > 0 (2)\n"
         "  --stand                stand up at once after start (default: damp until an\n"
         "                         operator commands `surefootctl stand`)\n"
         "  --no-balance           hold the stance in joint space after the stand-up (default:\n"
         "                         the WBC takes the standing robot over)\n"
         "  --no-lock-memory       do not mlockall\n"
         "Operator commands arrive over DDS (surefootctl). Walking is the MPC crawl without\n"
         "probing (walk --no-probe); a probing walk and return-safe are refused until the probing\n"
         "state machine exists. CYCLONEDDS_URI: the DDS configuration (default:\n"
         "loopback only); with DDS Security also SUREFOOT_DDS_PKI and SUREFOOT_DDS_IDENTITY=daemon\n"
         "(docs/dds-security.md).\n"
         "SIGTERM or SIGINT: controlled sit-down (or damping), then exit 0; a second one damps\n"
         "at once.\n";
}

Options ParseOptions(int argc, const char* const* argv) {
  Options options;
  options.daemon.stand_on_start = false;
  options.daemon.balance_after_stand_up = true;
  if (const char* robot = std::getenv("SUREFOOT_ROBOT"); robot != nullptr && robot[0] != '\0') {
    options.robot = robot;
  }
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      options.help = true;
      continue;
    }
    if (flag == "--stand") {
      options.daemon.stand_on_start = true;
      continue;
    }
    if (flag == "--no-balance") {
      options.daemon.balance_after_stand_up = false;
      continue;
    }
    if (flag == "--no-lock-memory") {
      options.daemon.lock_memory = false;
      continue;
    }
    const bool takes_value = flag == "--hal" || flag == "--config" || flag == "--scenario" ||
                             flag == "--rt-priority" ||
                             flag == "--rt-cpu" || flag == "--mpc-priority" ||
                             flag == "--mpc-cpu" || flag == "--state-segment" ||
                             flag == "--robot" || flag == "--telemetry-rate" ||
                             flag == "--map-source" ||
                             flag == "--sit-down-s";
    if (!takes_value) throw std::invalid_argument("unknown option \"" + std::string(flag) + "\"");
    if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value");
    const std::string_view value = argv[++i];
    if (flag == "--hal") {
      if (value != "sim" && value != "can") {
        throw std::invalid_argument("--hal takes sim or can, not \"" + std::string(value) + "\"");
      }
      options.hal = value;
    } else if (flag == "--config") {
      options.config_dir = std::string(value);
    } else if (flag == "--scenario") {
      options.scenario = std::string(value);
    } else if (flag == "--rt-priority") {
      options.daemon.rt.priority = ParseInt(flag, value);
    } else if (flag == "--rt-cpu") {
      options.daemon.rt.cpu = ParseInt(flag, value);
    } else if (flag == "--mpc-priority") {
      options.daemon.mpc.priority = ParseInt(flag, value);
    } else if (flag == "--mpc-cpu") {
      options.daemon.mpc.cpu = ParseInt(flag, value);
    } else if (flag == "--robot") {
      options.robot = value;
    } else if (flag == "--telemetry-rate") {
      options.telemetry_rate_hz = ParseDouble(flag, value);
    } else if (flag == "--map-source") {
      if (value != "sim" && value != "dds" && value != "none") {
        throw std::invalid_argument("--map-source takes sim, dds or none, not \"" +
                                    std::string(value) + "\"");
      }
      options.map_source = value;
    } else if (flag == "--sit-down-s") {
      const double seconds = ParseDouble(flag, value);
      if (!(seconds > 0.0 && seconds <= 600.0)) {
        throw std::invalid_argument("--sit-down-s " + std::string(value) + ": out of range (0, 600] s");
      }
      options.daemon.sit_down_duration = std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(seconds));
    } else {
      options.daemon.state_segment = value;
    }
  }
  if (options.map_source.empty()) options.map_source = options.hal == "sim" ? "sim" : "dds";
  if (options.map_source == "sim" && options.hal != "sim") {
    throw std::invalid_argument("--map-source sim needs --hal sim (the simulated world)");
  }
  ValidateDaemonConfig(options.daemon);
  return options;
}

}  // namespace surefoot::daemon
