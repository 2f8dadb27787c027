#include "sim/can_emulator.h"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>
#include <numbers>
#include <random>
#include <span>
#include <sstream>
#include <stdexcept>

#include <ode/ode.h>

#include "config/config_loader.h"
#include "hal/can/imu_protocol.h"
#include "hal/can/mit_protocol.h"
#include "hal/can/socket_can.h"
#include "model/robot_model.h"
#include "sim/scenario.h"
#include "sim/scenario_runner.h"
#include "sim/sim_config.h"
#include "sim/simulation.h"

namespace surefoot::sim {
namespace {

using std::chrono::nanoseconds;
namespace can = hal::can;

constexpr nanoseconds kImuPeriod = std::chrono::milliseconds(2);
constexpr nanoseconds kMaxBacklog = std::chrono::milliseconds(20);
constexpr nanoseconds kStatusPeriod = std::chrono::seconds(1);

nanoseconds MonotonicNow() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::chrono::seconds(now.tv_sec) + nanoseconds(now.tv_nsec);
}

std::string NeedValue(const std::vector<std::string>& args, std::size_t* i) {
  if (*i + 1 >= args.size()) throw UsageError(args[*i] + " needs a value");
  return args[++*i];
}

template <typename T>
T ParseNumber(const std::string& flag, const std::string& text) {
  T value{};
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    throw UsageError(flag + " " + text + ": not a number");
  }
  return value;
}

struct Bus {
  std::unique_ptr<can::CanSocket> socket;
  std::vector<can::CanFrame> out;
};

double TiltDeg(const RobotTruth& truth) {
  return std::acos(std::clamp(truth.X_WB.linear()(2, 2), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

double Seconds(nanoseconds t) { return std::chrono::duration<double>(t).count(); }

}  // namespace

model::Vector12 PowerOnPose() {
  model::Vector12 q;
  for (int leg = 0; leg < model::kNumLegs; ++leg) q.segment<3>(3 * leg) = model::Vector3(0.0, 1.2, -2.6);
  return q;
}

EmulatedMotors::EmulatedMotors(const config::RobotConfig& robot)
    : robot_(robot), motors_(robot.buses.size()) {
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const config::JointConfig& joint = robot_.joints[static_cast<std::size_t>(j)];
    if (joint.motor_id < 0 || joint.motor_id > 0xFF) {
      throw std::runtime_error("emulate: joint " + joint.name + ": motor_id " +
                               std::to_string(joint.motor_id) + " does not fit the reply's byte");
    }
    if (joint.bus < 0 || joint.bus >= static_cast<int>(motors_.size())) {
      throw std::runtime_error("emulate: joint " + joint.name + ": bus " +
                               std::to_string(joint.bus) + " is not one of robot.yaml's buses");
    }
    motors_[static_cast<std::size_t>(joint.bus)][static_cast<std::size_t>(joint.motor_id)].joint = j;
  }
}

EmulatedMotors::Handled EmulatedMotors::Handle(std::size_t bus, const can::CanFrame& frame,
                                               const hal::RobotState& state,
                                               hal::RobotCommand* command, can::CanFrame* reply) {
  if (bus >= motors_.size() || frame.extended || frame.remote || frame.id > 0xFF ||
      motors_[bus][frame.id].joint < 0) {
    return Handled::kIgnored;
  }
  Motor& motor = motors_[bus][frame.id];
  const auto j = static_cast<std::size_t>(motor.joint);
  const config::JointConfig& joint = robot_.joints[j];
  const config::MotorModel& mm = robot_.motor_models[static_cast<std::size_t>(joint.motor_model)];
  const can::CommandFrame decoded = can::DecodeCommand(frame, mm);
  if (decoded.status != can::FrameStatus::kOk) return Handled::kIgnored;
  const double d = joint.direction;
  const double n = mm.gear_ratio;
  hal::JointCommand& c = command->joints[j];
  switch (decoded.special) {
    case can::SpecialCommand::kEnterMotorMode: motor.enabled = true; break;
    case can::SpecialCommand::kExitMotorMode: motor.enabled = false; break;
    case can::SpecialCommand::kSetZero: break;
    case can::SpecialCommand::kNone:
      if (motor.enabled) {
        const can::MotorCommand& m = decoded.command;
        c.mode = hal::CommandMode::kPd;
        c.position = d * m.position / n + joint.zero_offset;
        c.velocity = d * m.velocity / n;
        c.kp = m.kp * n * n;
        c.kd = m.kd * n * n;
        c.torque = d * n * m.torque;
      }
      break;
  }
  if (!motor.enabled) c = hal::JointCommand{hal::CommandMode::kDamping, 0.0, 0.0, 0.0, 0.0, 0.0};
  const hal::JointState& js = state.joints[j];
  can::MotorReply values;
  values.position = d * (js.position - joint.zero_offset) * n;
  values.velocity = d * js.velocity * n;
  values.torque = d * js.torque / n;
  values.temperature = js.temperature;
  values.voltage = 24.0;
  *reply = can::EncodeReply(static_cast<std::uint8_t>(frame.id),
                            static_cast<std::uint32_t>(robot_.buses[bus].host_id), values, mm,
                            can::ReplyFormat::kTemperatureError);
  return decoded.special == can::SpecialCommand::kNone ? Handled::kCommand : Handled::kSpecial;
}

WallClockPacer::WallClockPacer(nanoseconds sim_start, nanoseconds wall_start,
                               nanoseconds max_backlog)
    : origin_(wall_start - sim_start), max_backlog_(max_backlog) {
  if (max_backlog.count() <= 0) std::abort();  // a programmer error
}

bool WallClockPacer::StepDue(nanoseconds sim, nanoseconds dt, nanoseconds wall) {
  const nanoseconds backlog = wall - origin_ - sim;
  if (backlog > max_backlog_) {
    // Too far behind to catch up by stepping faster: let the simulated time lag instead.
    origin_ += backlog - max_backlog_;
    behind_ += backlog - max_backlog_;
  }
  return sim + dt <= wall - origin_;
}

nanoseconds WallClockPacer::Until(nanoseconds sim, nanoseconds dt, nanoseconds wall) const {
  return std::max(nanoseconds::zero(), origin_ + sim + dt - wall);
}

EmulateOptions ParseEmulateArguments(const std::vector<std::string>& args) {
  EmulateOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag == "--can") {
      std::stringstream list(NeedValue(args, &i));
      for (std::string name; std::getline(list, name, ',');) {
        if (name.empty()) throw UsageError("--can: an empty interface name");
        options.interfaces.push_back(name);
      }
    } else if (flag == "--scenario") {
      options.scenario = NeedValue(args, &i);
    } else if (flag == "--config") {
      options.config_dir = NeedValue(args, &i);
    } else if (flag == "--silent-bus") {
      options.silent_bus = ParseNumber<int>(flag, NeedValue(args, &i));
      if (options.silent_bus < 0) throw UsageError("--silent-bus: a bus index >= 0");
    } else if (flag == "--silent-on-signal") {
      options.silent_on_signal = true;
    } else if (flag == "--drop-share") {
      const std::string text = NeedValue(args, &i);
      options.drop_share = ParseNumber<double>(flag, text);
      if (!(options.drop_share >= 0.0 && options.drop_share < 1.0)) {
        throw UsageError("--drop-share " + text + ": out of range (allowed [0, 1))");
      }
    } else if (flag == "--seed") {
      options.seed = ParseNumber<std::uint64_t>(flag, NeedValue(args, &i));
    } else {
      throw UsageError("emulate: unknown argument " + flag);
    }
  }
  if (options.interfaces.empty()) throw UsageError("emulate needs --can IFACE[,IFACE...]");
  return options;
}

EmulatorCounters RunEmulator(const EmulateOptions& options, const std::atomic<bool>& stop,
                             const std::atomic<int>& toggles, std::ostream& log) {
  const config::RobotConfig robot = config::LoadRobotConfig(options.config_dir / "robot.yaml");
  if (options.interfaces.size() != robot.buses.size()) {
    throw std::runtime_error("emulate: --can names " + std::to_string(options.interfaces.size()) +
                             " interfaces, but " + robot.source_file.string() + " has " +
                             std::to_string(robot.buses.size()) + " buses (one interface per bus)");
  }
  if (options.silent_bus >= static_cast<int>(robot.buses.size())) {
    throw std::runtime_error("emulate: --silent-bus " + std::to_string(options.silent_bus) +
                             " is out of range (allowed 0.." +
                             std::to_string(robot.buses.size() - 1) + ")");
  }
  const SimConfig sim_config = LoadSimConfig(options.config_dir / "sim.yaml");
  const Scenario scenario = LoadScenario(options.scenario);
  const model::RobotModel model = model::RobotModel::LoadFromFile(robot.urdf);
  // The robot lies crouched at the start, as after power-on: the daemon stands it up.
  Simulation sim(model, sim_config, scenario.terrain, scenario.start, PowerOnPose(), options.seed);
  SimHardware& hardware = sim.hardware();
  if (hardware.Init() != hal::TransitionStatus::kOk ||
      hardware.Configure() != hal::TransitionStatus::kOk ||
      hardware.Activate() != hal::TransitionStatus::kOk) {
    throw std::runtime_error("emulate: sim hardware: " + hardware.last_error());
  }
  // A motor outside motor mode brakes with its phases shorted (damping, the motor model's default
  // kd), as the Aliengo's do unpowered; no stiffness, so the crouched robot settles onto its belly.
  hal::RobotCommand command{};
  for (hal::JointCommand& joint : command.joints) joint.mode = hal::CommandMode::kDamping;
  hardware.Write(command);

  EmulatedMotors motors(robot);
  std::vector<Bus> buses(robot.buses.size());
  for (std::size_t b = 0; b < buses.size(); ++b) {
    can::SocketOptions socket_options;
    socket_options.error_frames = false;
    buses[b].socket = std::make_unique<can::CanSocket>(options.interfaces[b], socket_options);
    buses[b].out.reserve(256);
  }
  std::vector<pollfd> fds;
  for (const Bus& bus : buses) fds.push_back(pollfd{bus.socket->fd(), POLLIN, 0});

  std::mt19937_64 random(options.seed);
  std::bernoulli_distribution drop(options.drop_share);
  EmulatorCounters counters;
  bool silent = options.silent_bus >= 0 && !options.silent_on_signal;
  int seen_toggles = toggles.load();
  std::array<can::CanFrame, can::CanSocket::kMaxBatch> rx{};
  std::uint8_t imu_counter = 0;
  const nanoseconds dt = std::chrono::duration_cast<nanoseconds>(
      std::chrono::duration<double>(sim.world().dt()));

  // The physics runs on a thread of its own, so that the buses are answered at once (and the IMU
  // sends at its rate) even where one physics step takes longer than a control cycle; the two
  // threads meet here, under the mutex: the commands latched, the state measured, the truth.
  struct Shared {
    std::mutex mutex;
    hal::RobotCommand command;
    bool command_changed = false;
    hal::RobotState state;
    nanoseconds sim_time{0};
    double height_m = 0.0;
    double tilt_deg = 0.0;
    nanoseconds behind{0};
  } shared;
  shared.command = command;
  hardware.Read(&shared.state);
  shared.sim_time = sim.world().time();
  std::atomic<bool> physics_stop{false};
  const nanoseconds ready_wall = MonotonicNow();
  const nanoseconds ready_sim = sim.world().time();

  std::thread physics([&] {
    WallClockPacer pacer(ready_sim, ready_wall, kMaxBacklog);
    hal::RobotState measured;
    while (!physics_stop.load(std::memory_order_relaxed)) {
      if (!pacer.StepDue(sim.world().time(), dt, MonotonicNow())) {
        const nanoseconds wait = pacer.Until(sim.world().time(), dt, MonotonicNow());
        const timespec pause{0, static_cast<long>(std::min<std::int64_t>(wait.count(), 1000000))};
        nanosleep(&pause, nullptr);
        continue;
      }
      {
        const std::lock_guard<std::mutex> lock(shared.mutex);
        if (shared.command_changed) hardware.Write(shared.command);
        shared.command_changed = false;
      }
      sim.Step();  // the motors execute the commands latched so far
      hardware.Read(&measured);
      const RobotTruth& truth = sim.robot().truth();
      const std::lock_guard<std::mutex> lock(shared.mutex);
      shared.state = measured;
      shared.sim_time = sim.world().time();
      shared.height_m = truth.X_WB.translation().z();
      shared.tilt_deg = TiltDeg(truth);
      shared.behind = pacer.behind();
    }
  });
  // Stops the physics thread however this function is left.
  struct JoinPhysics {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~JoinPhysics() {
      stop = true;
      if (thread.joinable()) thread.join();
    }
  } join_physics{physics_stop, physics};

  nanoseconds next_imu = ready_sim;  // simulated time
  nanoseconds status_wall = ready_wall;
  nanoseconds status_sim = ready_sim;
  bool warned_slow = false;
  log << "surefoot-sim emulate: ready: " << buses.size() << " buses, scenario " << scenario.name
      << std::endl;

  // Queues `frame` on `bus` unless the bus is silent or the frame is dropped.
  auto send = [&](std::size_t b, const can::CanFrame& frame) {
    if (silent && static_cast<int>(b) == options.silent_bus) {
      ++counters.frames_silenced;
    } else if (options.drop_share > 0.0 && drop(random)) {
      ++counters.frames_dropped;
    } else {
      buses[b].out.push_back(frame);
    }
  };

  auto flush = [&] {
    for (Bus& bus : buses) {
      std::span<const can::CanFrame> pending(bus.out);
      while (!pending.empty()) {
        const can::CanSocket::Result sent = bus.socket->Send(pending);
        pending = pending.subspan(sent.count);
        if (sent.status != can::IoStatus::kOk) break;  // a full queue: the bus loses them
      }
      bus.out.clear();
    }
  };

  while (!stop.load(std::memory_order_relaxed)) {
    const int now_toggles = toggles.load(std::memory_order_relaxed);
    if (now_toggles != seen_toggles && options.silent_bus >= 0) {
      silent = ((now_toggles - seen_toggles) % 2 != 0) ? !silent : silent;
      log << "surefoot-sim emulate: bus " << options.silent_bus << (silent ? " silent" : " answering")
          << std::endl;
    }
    seen_toggles = now_toggles;

    // Sleep until a frame comes, at most a physics step (the IMU may be due after it).
    const timespec timeout{0, static_cast<long>(std::min<std::int64_t>(dt.count(), 5000000))};
    ppoll(fds.data(), static_cast<nfds_t>(fds.size()), &timeout, nullptr);

    // A motor answers every frame at once, with the state of the last physics step.
    for (std::size_t b = 0; b < buses.size(); ++b) {
      for (;;) {
        can::BusEvents events;
        const can::CanSocket::Result got = buses[b].socket->Receive(rx, &events);
        if (got.count == 0) break;
        counters.frames_received += got.count;
        const std::lock_guard<std::mutex> lock(shared.mutex);
        for (std::size_t i = 0; i < got.count; ++i) {
          can::CanFrame reply;
          switch (motors.Handle(b, rx[i], shared.state, &shared.command, &reply)) {
            case EmulatedMotors::Handled::kIgnored: ++counters.ignored; continue;
            case EmulatedMotors::Handled::kCommand: ++counters.commands; break;
            case EmulatedMotors::Handled::kSpecial: ++counters.specials; break;
          }
          shared.command_changed = true;
          send(b, reply);
          ++counters.replies_sent;
        }
      }
    }
    flush();

    // The IMU samples every kImuPeriod of simulated time: where the physics is slow, so is it (a
    // sample of a world that has not moved would only load the bus and the CPU).
    const nanoseconds wall = MonotonicNow();
    can::ImuSample sample;
    bool imu_due = false;
    {
      const std::lock_guard<std::mutex> lock(shared.mutex);
      if (shared.sim_time >= next_imu) {
        imu_due = true;
        next_imu = shared.sim_time + kImuPeriod;
        sample.quaternion_WB = shared.state.imu.quaternion_WB;
        sample.gyro_B = shared.state.imu.gyro_B;
        sample.accel_B = shared.state.imu.accel_B;
      }
    }
    if (imu_due) {
      for (const can::CanFrame& frame : can::EncodeImuSample(
               sample, imu_counter++, static_cast<std::uint32_t>(robot.imu.base_id))) {
        send(static_cast<std::size_t>(robot.imu.bus), frame);
      }
      ++counters.imu_samples;
      flush();
    }

    if (wall - status_wall >= kStatusPeriod) {
      nanoseconds sim_time;
      double height_m;
      double tilt_deg;
      nanoseconds behind;
      {
        const std::lock_guard<std::mutex> lock(shared.mutex);
        sim_time = shared.sim_time;
        height_m = shared.height_m;
        tilt_deg = shared.tilt_deg;
        behind = shared.behind;
      }
      const double factor = Seconds(sim_time - status_sim) / Seconds(wall - status_wall);
      log << "surefoot-sim emulate: status: sim " << Seconds(sim_time) << " s, real-time factor "
          << factor << ", behind " << Seconds(behind) << " s, trunk at " << height_m << " m, tilt "
          << tilt_deg << " deg" << std::endl;
      if (factor < kSlowRealTimeFactor && !warned_slow) {
        warned_slow = true;
        log << "surefoot-sim emulate: warning: the physics runs at " << factor
            << " x real time here; a controller on the wall clock moves that much faster for the "
               "emulated robot"
            << std::endl;
      }
      status_wall = wall;
      status_sim = sim_time;
    }
  }
  physics_stop = true;
  physics.join();
  const RobotTruth& truth = sim.robot().truth();
  counters.trunk_height_m = truth.X_WB.translation().z();
  counters.trunk_tilt_deg = TiltDeg(truth);
  hardware.Deactivate();
  counters.sim_time_s = Seconds(sim.world().time());
  counters.wall_time_s = Seconds(MonotonicNow() - ready_wall);
  counters.behind_s = Seconds(shared.behind);
  counters.real_time_factor =
      counters.wall_time_s > 0.0 ? Seconds(sim.world().time() - ready_sim) / counters.wall_time_s : 0.0;
  return counters;
}

}  // namespace surefoot::sim
