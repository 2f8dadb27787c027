// surefootd: the Surefoot controller daemon (docs/architecture.md, "Programs"). Loads
// DIR/robot.yaml and DIR/controller.yaml, brings up the chosen hal (--hal sim: the ODE world of
// --scenario in process, paced by the wall clock, with DIR/sim.yaml; --hal can: the motor buses of
// robot.yaml), runs the rt, supervisor (and, once it exists, mpc) loops, and on SIGTERM or SIGINT
// sits the robot down (or damps) and exits 0. Operators command it over DDS (the bridge thread,
// daemon/dds_bridge.h, in the partition of --robot): stand, damp, stop, e-stop, reset. Under systemd: systemd/surefootd.service
// (Type=notify, WatchdogSec).

#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "config/config_loader.h"
#include "daemon/async_log.h"
#include "daemon/bridge_wiring.h"
#include "daemon/daemon.h"
#include "daemon/dds_bridge.h"
#include "daemon/instance_lock.h"
#include "daemon/options.h"
#include "daemon/signals.h"
#include "hal/hardware.h"
#include "idl/dds_entities.h"
#include "model/robot_model.h"
#include "sim/paced_sim_hardware.h"
#include "sim/scenario.h"
#include "sim/sim_config.h"
#include "sim/simulation.h"
#if SUREFOOT_HAVE_HAL_CAN
#include "hal/can/can_hardware.h"
#endif

namespace surefoot::daemon {
namespace {

constexpr double kGravity = 9.81;  // m/s^2, the real robot's feed-forward

// robot.yaml's joint limits (what the safety supervisor allows) inside the URDF's (the joint's
// travel): a wider robot.yaml would let the controller drive a joint past its stop.
void CheckJointLimitsInsideModel(const config::RobotConfig& robot, const model::RobotModel& model) {
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const auto& yaml = robot.joints[static_cast<std::size_t>(j)];
    const model::JointLimits& urdf = model.joint_limits(j);
    if (yaml.lower >= urdf.lower && yaml.upper <= urdf.upper) continue;
    std::ostringstream text;
    text << "robot.yaml: joints[" << j << "] (" << yaml.name << "): limits [" << yaml.lower
         << ", " << yaml.upper << "] rad are wider than the URDF's " << robot.urdf.string()
         << " [" << urdf.lower << ", " << urdf.upper
         << "] rad: robot.yaml's limits must lie inside the joint's travel";
    throw std::invalid_argument(text.str());
  }
}

// The world's physics step must divide the rt period, as surefoot-sim requires for lock-step:
// the paced hardware advances the world by whole steps per cycle.
sim::SimConfig CheckedSimConfig(sim::SimConfig config, const config::ControllerConfig& controller) {
  const double dt = std::chrono::duration<double>(config.world.time_step).count();
  const double rate_hz = controller.loops.wbc_rate_hz;
  const long steps = std::lround(1.0 / (rate_hz * dt));
  if (!(dt > 0.0) || steps < 1 || std::abs(static_cast<double>(steps) * dt * rate_hz - 1.0) > 1e-9) {
    std::ostringstream text;
    text << "sim.yaml: world.time_step_s = " << dt
         << " s does not divide the controller period 1 / loops.wbc_rate_hz = " << 1.0 / rate_hz
         << " s: a whole number of physics steps per rt cycle is needed";
    throw std::invalid_argument(text.str());
  }
  return config;
}

// The in-process world and its paced hardware (--hal sim).
struct SimBackend {
  SimBackend(const model::RobotModel& model, const Options& options,
             const config::ControllerConfig& controller)
      : config(CheckedSimConfig(sim::LoadSimConfig(options.config_dir / "sim.yaml"), controller)),
        scenario(sim::LoadScenario(options.scenario)),
        simulation(model, config, scenario.terrain, scenario.start,
                   model::Vector12(options.daemon.sit_pose.data()), scenario.default_seed),
        hardware(simulation) {}
  sim::SimConfig config;
  sim::Scenario scenario;
  sim::Simulation simulation;
  sim::PacedSimHardware hardware;
};

// The bridge, or an error that names the settings to check: Cyclone's own message (printed
// above ours) does not say which variable is wrong.
std::unique_ptr<DdsBridge> MakeBridge(const BridgeConfig& config, BridgeHooks hooks) {
  try {
    return std::make_unique<DdsBridge>(config, std::move(hooks));
  } catch (const dds::DdsError& error) {
    throw std::runtime_error(
        std::string(error.what()) +
        (error.code() == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY
             ? " (this DDS identity's permissions do not allow the daemon's topics: run surefootd "
               "with SUREFOOT_DDS_IDENTITY=daemon, docs/dds-security.md)"
             : " (check CYCLONEDDS_URI and, with DDS Security, SUREFOOT_DDS_PKI and "
               "SUREFOOT_DDS_IDENTITY; Cyclone's own message is above)"));
  }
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
  const model::RobotModel model = model::RobotModel::LoadFromFile(robot.urdf);
  CheckJointLimitsInsideModel(robot, model);
  // One controller per robot, and per CAN bus: before anything touches the hardware.
  std::vector<std::string> buses;
  if (options.hal == "can") {
    for (const auto& bus : robot.buses) buses.push_back(bus.interface);
  }
  const InstanceLock instance(options.robot, buses);

  std::optional<SimBackend> sim;
  std::unique_ptr<hal::Hardware> can;
#if SUREFOOT_HAVE_HAL_CAN
  hal::can::CanHardware* can_hardware = nullptr;
#endif
  hal::Hardware* hardware = nullptr;
  double gravity = kGravity;
  if (options.hal == "sim") {
    sim.emplace(model, options, controller);
    hardware = &sim->hardware;
    gravity = sim->config.world.gravity_mps2;
  } else {
#if SUREFOOT_HAVE_HAL_CAN
    hal::can::CanHardwareOptions can_options;
    can_options.damping_kd = controller.stand_up.damping_kd;
    auto made = std::make_unique<hal::can::CanHardware>(robot, can_options);
    can_hardware = made.get();
    can = std::move(made);
    hardware = can.get();
#else
    throw std::runtime_error("--hal " + options.hal + " is not part of this build");
#endif
  }
  const StandTorques feed_forward{
      CalcStandingGravityTorques(model, robot.nominal_stance, gravity),
      CalcStandingGravityTorques(model, options.daemon.sit_pose, gravity)};
  CommandQueue commands;
  Daemon daemon(*hardware, robot, controller, options.daemon, feed_forward, &commands);
  BridgeConfig bridge_config;
  bridge_config.robot = options.robot;
  bridge_config.telemetry_rate_hz = options.telemetry_rate_hz;
  bridge_config.limits.locomotion = true;  // the crawl MPC (Locomotion) on the mpc thread
  // A probing walk and return-safe need a probing component, which Locomotion reports.
  bridge_config.limits.probing = daemon.locomotion().probing_available();
  // The crawl walks at most at the gait's pace (one target distance per stride; slower: shorter
  // steps, mpc::CrawlWalker::Walk) and does not turn: a faster walk is refused with this range.
  // The probing walk cannot choose its speed (it moves when its footholds are probed): it is
  // sent at the pace, surefootctl's default, and any other speed is refused.
  const double pace = controller.gait.target_distance_m / controller.gait.stride_duration_s;
  bridge_config.limits.max_speed = pace * (1.0 + 1e-9);
  bridge_config.limits.min_speed = 0.0;  // (0, max]
  bridge_config.limits.probing_speed = pace;
  {
    std::ostringstream note;
    note << " (the crawl's fastest is the gait's pace: " << controller.gait.target_distance_m
         << " m per " << controller.gait.stride_duration_s << " s stride = " << pace
         << " m/s; slower walks take shorter steps)";
    bridge_config.limits.speed_note = note.str();
    bridge_config.limits.probing_speed_note =
        " (the probing walk moves one probed foothold at a time and cannot walk at a chosen "
        "speed: send the default, the crawl's pace; --speed is for --no-probe walks)";
  }
  bridge_config.limits.max_yaw_rate = 0.0;
  // Before the hardware is activated: a DDS or security misconfiguration stops us here.
  const std::unique_ptr<DdsBridge> bridge =
      MakeBridge(bridge_config, DaemonBridgeHooks(daemon, &commands));
  daemon.Start();
  bridge->Start();
  std::fprintf(stderr, "surefootd: running with --hal %s, config %s%s%s; robot '%s' on DDS\n",
               options.hal.c_str(), options.config_dir.c_str(), sim ? ", scenario " : "",
               sim ? options.scenario.c_str() : "", options.robot.c_str());
  const int code = daemon.RunUntilSignal(signals);
  bridge->Stop();
  const BridgeStats stats = bridge->stats();
  AsyncLog::Instance().Printf(
      "surefootd: dds: %llu commands received, %llu accepted, %llu refused (%llu rate-limited "
      "unanswered or answered, %llu superseded, %llu lost to a full intake), %llu e-stops; "
      "log lines dropped: %llu",
      static_cast<unsigned long long>(stats.commands_received),
      static_cast<unsigned long long>(stats.commands_accepted),
      static_cast<unsigned long long>(stats.commands_refused),
      static_cast<unsigned long long>(stats.rate_limited),
      static_cast<unsigned long long>(stats.superseded),
      static_cast<unsigned long long>(stats.intake_overflows),
      static_cast<unsigned long long>(stats.estops_received),
      static_cast<unsigned long long>(AsyncLog::Instance().dropped()));
#if SUREFOOT_HAVE_HAL_CAN
  // The threads have stopped: the counters are safe to read here.
  for (std::size_t b = 0; can_hardware != nullptr && b < robot.buses.size(); ++b) {
    const hal::can::BusCounters& c = can_hardware->counters(static_cast<int>(b));
    std::fprintf(stderr,
                 "surefootd: bus %s: sent %llu, received %llu, replies %llu, imu %llu, "
                 "garbage %llu, missed %llu, error frames %llu\n",
                 robot.buses[b].interface.c_str(), static_cast<unsigned long long>(c.frames_sent),
                 static_cast<unsigned long long>(c.frames_received),
                 static_cast<unsigned long long>(c.replies),
                 static_cast<unsigned long long>(c.imu_frames),
                 static_cast<unsigned long long>(c.garbage_frames),
                 static_cast<unsigned long long>(c.missed_replies),
                 static_cast<unsigned long long>(c.error_frames));
  }
#endif
  return code;
}

}  // namespace
}  // namespace surefoot::daemon

int main(int argc, char** argv) {
  int code = 1;
  try {
    code = surefoot::daemon::Main(argc, argv);
  } catch (const std::exception& error) {
    surefoot::daemon::AsyncLog::Instance().Printf("surefootd: %s", error.what());
  }
  // The log's last lines, unless stderr takes no more (then exit without them).
  surefoot::daemon::AsyncLog::Instance().Flush(2000);
  return code;
}
