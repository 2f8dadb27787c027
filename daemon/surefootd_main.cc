// surefootd: the Surefoot controller daemon (ARCHITECTURE.md "Programs"). Loads
// DIR/robot.yaml and DIR/controller.yaml, brings up the chosen hal, runs the rt, supervisor
// (and, once it exists, mpc) loops, and on SIGTERM or SIGINT sits the robot down (or damps) and
// exits 0. Under systemd: systemd/surefootd.service (Type=notify, WatchdogSec).

#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

#include "config/config_loader.h"
#include "daemon/daemon.h"
#include "daemon/options.h"
#include "daemon/signals.h"
#include "hal/hardware.h"
#if SUREFOOT_HAVE_HAL_CAN
#include "hal/can/can_hardware.h"
#endif

namespace surefoot::daemon {
namespace {

std::unique_ptr<hal::Hardware> MakeHardware(const std::string& name,
                                            const config::RobotConfig& robot,
                                            const config::ControllerConfig& controller) {
#if SUREFOOT_HAVE_HAL_CAN
  if (name == "can") {
    hal::can::CanHardwareOptions options;
    options.damping_kd = controller.stand_up.damping_kd;
    return std::make_unique<hal::can::CanHardware>(robot, options);
  }
#else
  static_cast<void>(robot);
  static_cast<void>(controller);
#endif
  throw std::runtime_error("--hal " + name + " is not part of this build");
}

int Main(int argc, char** argv) {
  const Options options = ParseOptions(argc, argv);
  if (options.help) {
    std::fputs(Usage().c_str(), stdout);
    return 0;
  }
  TerminationSignals signals;  // before any thread starts, so that every thread blocks them
  const config::RobotConfig robot = config::LoadRobotConfig(options.config_dir / "robot.yaml");
  const config::ControllerConfig controller =
      config::LoadControllerConfig(options.config_dir / "controller.yaml");
  config::CheckConfigsCompatible(robot, controller);
  const std::unique_ptr<hal::Hardware> hardware = MakeHardware(options.hal, robot, controller);
  Daemon daemon(*hardware, robot, controller, options.daemon);
  daemon.Start();
  std::fprintf(stderr, "surefootd: running with --hal %s, config %s\n", options.hal.c_str(),
               options.config_dir.c_str());
  return daemon.RunUntilSignal(signals);
}

}  // namespace
}  // namespace surefoot::daemon

int main(int argc, char** argv) {
  try {
    return surefoot::daemon::Main(argc, argv);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "surefootd: %s\n", error.what());
    return 1;
  }
}
