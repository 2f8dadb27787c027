#include "hal/can/can_hardware.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <set>
#include <sstream>
#include <utility>

namespace surefoot::hal::can {

struct CanHardware::Bus {
  int index = 0;
  std::uint32_t host_id = 0;
  std::unique_ptr<CanSocket> socket;
  std::array<int, kMaxMotorId + 1> joint_of_motor{};  // motor id -> joint, -1 if none
  std::array<int, kNumJoints> joints{};
  int num_joints = 0;
  std::array<CanFrame, kNumJoints> tx{};
  BusCounters counters{};
  std::uint32_t cycle_events = kBusEventNone;  // BusEvent flags since the last Read
  bool bus_off = false;                        // latched until kRestarted
  bool io_failed = false;                      // the socket reported kDown or kError
};

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxDrainRounds = 16;  // bounds the work one flooding bus can cause per Read

std::string JointLabel(const config::RobotConfig& config, int j) {
  return "joints[" + std::to_string(j) + "] (" + config.joints[j].name + ")";
}

}  // namespace

CanHardware::CanHardware(config::RobotConfig config, CanHardwareOptions options)
    : config_(std::move(config)), options_(options), imu_(static_cast<std::uint32_t>(config_.imu.base_id)) {}

CanHardware::~CanHardware() = default;

std::string CanHardware::CheckConfig() const {
  std::ostringstream out;
  const int num_models = static_cast<int>(config_.motor_models.size());
  if (num_models == 0) out << "motor_models: empty; at least one motor model is needed\n";
  for (int m = 0; m < num_models; ++m) {
    const std::string problem =
        CheckMotorModel(config_.motor_models[m], "motor_models[" + std::to_string(m) + "]");
    if (!problem.empty()) out << problem << "\n";
  }
  if (config_.reply_timeout.count() < 1 || config_.reply_timeout.count() > 1000) {
    out << "reply_timeout = " << config_.reply_timeout.count() << " ms; allowed: 1..1000 ms\n";
  }
  if (config_.max_missed_replies < 1 || config_.max_missed_replies > 1000) {
    out << "max_missed_replies = " << config_.max_missed_replies << "; allowed: 1..1000\n";
  }

  const int num_buses = static_cast<int>(config_.buses.size());
  if (num_buses < 1 || num_buses > config::kMaxBuses) {
    out << "buses: " << num_buses << " buses; allowed: 1.." << config::kMaxBuses << "\n";
  }
  const auto bus_ok = [&](int b) { return b >= 0 && b < num_buses && b < config::kMaxBuses; };
  const std::string bus_range = "allowed: 0.." + std::to_string(num_buses - 1) + " (index into buses)";
  std::array<bool, config::kMaxBuses> used{};
  for (int j = 0; j < kNumJoints; ++j) {
    const int b = config_.joints[j].bus;
    if (bus_ok(b)) used[b] = true;
  }
  const int imu_bus = config_.imu.bus;
  if (bus_ok(imu_bus)) used[imu_bus] = true;
  for (int b = 0; b < std::min(num_buses, config::kMaxBuses); ++b) {
    if (!used[b]) continue;
    const config::BusConfig& bus = config_.buses[b];
    const std::string field = "buses[" + std::to_string(b) + "]";
    if (bus.interface.empty() || bus.interface.size() > 15) {
      out << field << ".interface = '" << bus.interface << "' (" << bus.interface.size()
          << " characters); allowed: a network interface name of 1..15 characters\n";
    }
    for (int other = 0; other < b; ++other) {
      if (used[other] && !bus.interface.empty() && config_.buses[other].interface == bus.interface) {
        out << field << ".interface = '" << bus.interface << "' is also buses[" << other
            << "].interface; each bus needs its own interface\n";
      }
    }
    if (bus.host_id < 0 || bus.host_id > static_cast<int>(kStandardIdMask)) {
      out << field << ".host_id = " << bus.host_id << "; allowed: 0..2047 (11-bit CAN id)\n";
    }
    if (bus.bitrate < 1 || bus.bitrate > 1000000) {
      out << field << ".bitrate = " << bus.bitrate << " bit/s; allowed: 1..1000000 (classic CAN)\n";
    }
  }

  std::set<std::pair<int, int>> ids;  // (bus, motor id)
  for (int j = 0; j < kNumJoints; ++j) {
    const config::JointConfig& joint = config_.joints[j];
    const std::string field = JointLabel(config_, j);
    const bool joint_bus_ok = bus_ok(joint.bus);
    if (!joint_bus_ok) out << field << ".bus = " << joint.bus << "; " << bus_range << "\n";
    if (joint.motor_id < 1 || joint.motor_id > kMaxMotorId) {
      out << field << ".motor_id = " << joint.motor_id << "; allowed: 1.." << kMaxMotorId
          << " (the reply carries the motor id in one byte)\n";
    } else if (joint_bus_ok) {
      if (joint.motor_id == config_.buses[joint.bus].host_id) {
        out << field << ".motor_id = " << joint.motor_id << " is buses[" << joint.bus
            << "].host_id; a motor needs an id of its own\n";
      }
      if (!ids.insert({joint.bus, joint.motor_id}).second) {
        out << field << ".motor_id = " << joint.motor_id << " is used twice on bus " << joint.bus
            << "; allowed: one motor per id and bus\n";
      }
      if (joint.bus == imu_bus && joint.motor_id >= config_.imu.base_id &&
          joint.motor_id < config_.imu.base_id + kImuFrameCount) {
        out << field << ".motor_id = " << joint.motor_id << " is one of the IMU's ids "
            << config_.imu.base_id << ".." << config_.imu.base_id + kImuFrameCount - 1 << " on bus "
            << imu_bus << "\n";
      }
    }
    if (joint.direction != 1 && joint.direction != -1) {
      out << field << ".direction = " << joint.direction << "; allowed: 1 or -1\n";
    }
    if (!std::isfinite(joint.zero_offset)) {
      out << field << ".zero_offset = " << joint.zero_offset << " rad; allowed: a finite value\n";
    }
    if (joint.motor_model < 0 || joint.motor_model >= num_models) {
      out << field << ".motor_model = " << joint.motor_model << "; allowed: 0.." << num_models - 1
          << " (index into motor_models)\n";
    } else if (joint.lower < joint.upper && CheckMotorModel(config_.motor_models[joint.motor_model], "").empty() &&
               std::isfinite(joint.zero_offset) && (joint.direction == 1 || joint.direction == -1)) {
      // The joint's whole range must be representable in the motor's position field.
      const config::MotorModel& model = config_.motor_models[joint.motor_model];
      const double a = joint.direction * (joint.lower - joint.zero_offset) * model.gear_ratio;
      const double b = joint.direction * (joint.upper - joint.zero_offset) * model.gear_ratio;
      if (std::min(a, b) < model.p_min || std::max(a, b) > model.p_max) {
        out << field << ": limits [" << joint.lower << ", " << joint.upper
            << "] rad are motor positions [" << std::min(a, b) << ", " << std::max(a, b)
            << "] rad, outside motor_models[" << joint.motor_model << "] ('" << model.name
            << "') p range [" << model.p_min << ", " << model.p_max << "] rad\n";
      }
    }
  }

  if (!bus_ok(imu_bus)) {
    out << "imu.bus = " << imu_bus << "; " << bus_range << "\n";
  } else {
    const int base = config_.imu.base_id;
    if (base < 0 || base + kImuFrameCount - 1 > static_cast<int>(kStandardIdMask)) {
      out << "imu.base_id = " << base << "; allowed: 0.." << kStandardIdMask - kImuFrameCount + 1
          << " (the IMU uses ids base_id..base_id+2)\n";
    } else if (config_.buses[imu_bus].host_id >= base &&
               config_.buses[imu_bus].host_id < base + kImuFrameCount) {
      out << "imu.base_id = " << base << ": its ids " << base << ".." << base + kImuFrameCount - 1
          << " include buses[" << imu_bus << "].host_id = " << config_.buses[imu_bus].host_id << "\n";
    }
  }
  std::string text = out.str();
  if (!text.empty()) text.pop_back();
  return text;
}

TransitionStatus CanHardware::Init() {
  rt_problem_ = static_cast<int>(RtProblem::kNone);
  if (lifecycle_ != Lifecycle::kUnconfigured || initialized_) {
    transition_error_ = "Init: already initialised";
    return TransitionStatus::kError;
  }
  transition_error_ = CheckConfig();
  if (!transition_error_.empty()) {
    transition_error_ = "robot config refused by the CAN hardware:\n" + transition_error_;
    return TransitionStatus::kError;
  }
  initialized_ = true;
  return TransitionStatus::kOk;
}

TransitionStatus CanHardware::Configure() {
  rt_problem_ = static_cast<int>(RtProblem::kNone);
  if (!initialized_ || lifecycle_ != Lifecycle::kUnconfigured) {
    transition_error_ = std::string("Configure: needs a successful Init and an unconfigured hardware (it is ") +
                        std::string(ToString(lifecycle_)) + ")";
    return TransitionStatus::kError;
  }
  std::vector<std::unique_ptr<Bus>> buses;
  std::array<Bus*, config::kMaxBuses> by_index{};
  try {
    for (int b = 0; b < static_cast<int>(config_.buses.size()); ++b) {
      bool used = config_.imu.bus == b;
      for (const auto& joint : config_.joints) used = used || joint.bus == b;
      if (!used) continue;
      auto bus = std::make_unique<Bus>();
      bus->index = b;
      bus->host_id = static_cast<std::uint32_t>(config_.buses[b].host_id);
      bus->joint_of_motor.fill(-1);
      for (int j = 0; j < kNumJoints; ++j) {
        if (config_.joints[j].bus != b) continue;
        bus->joint_of_motor[config_.joints[j].motor_id] = j;
        bus->joints[bus->num_joints++] = j;
      }
      bus->socket = std::make_unique<CanSocket>(config_.buses[b].interface, options_.socket);
      by_index[b] = bus.get();
      buses.push_back(std::move(bus));
    }
  } catch (const std::exception& e) {
    transition_error_ = std::string("Configure: ") + e.what();
    return TransitionStatus::kError;
  }
  buses_ = std::move(buses);
  bus_of_index_ = by_index;
  imu_bus_ = bus_of_index_[config_.imu.bus];
  imu_ = ImuAssembler(static_cast<std::uint32_t>(config_.imu.base_id));
  imu_state_ = ImuState{};
  imu_age_ = 0;
  state_ = RobotState{};
  awaiting_.fill(false);
  fresh_.fill(false);
  missed_.fill(0);
  not_reporting_.fill(false);
  motor_faults_.fill(kJointOk);
  lifecycle_ = Lifecycle::kInactive;
  transition_error_.clear();
  return TransitionStatus::kOk;
}

std::string CanHardware::SendSpecialToAll(SpecialCommand special) {
  std::string failed;
  for (auto& bus : buses_) {
    for (int k = 0; k < bus->num_joints; ++k) {
      const int j = bus->joints[k];
      bus->tx[k] = EncodeSpecial(static_cast<std::uint32_t>(config_.joints[j].motor_id), special);
      awaiting_[j] = true;
    }
    const auto sent = bus->socket->Send(std::span<const CanFrame>(bus->tx.data(), bus->num_joints));
    bus->counters.frames_sent += sent.count;
    bus->counters.tx_refused += static_cast<std::uint64_t>(bus->num_joints) - sent.count;
    if (sent.count < static_cast<std::size_t>(bus->num_joints)) {
      failed += " bus " + std::to_string(bus->index) + " '" + bus->socket->interface() + "' (" +
                ToString(sent.status) + (sent.error != 0 ? std::string(": ") + std::strerror(sent.error) : "") +
                ")";
    }
  }
  return failed;
}

template <typename Done>
void CanHardware::WaitFor(Clock::time_point deadline, Done done) {
  std::array<pollfd, config::kMaxBuses> fds{};
  for (std::size_t i = 0; i < buses_.size(); ++i) fds[i] = {buses_[i]->socket->fd(), POLLIN, 0};
  Drain();
  while (!done()) {
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) return;
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
    const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
    if (::ppoll(fds.data(), buses_.size(), &ts, nullptr) < 0 && errno != EINTR) return;
    Drain();
  }
}

TransitionStatus CanHardware::Activate() {
  rt_problem_ = static_cast<int>(RtProblem::kNone);
  if (lifecycle_ != Lifecycle::kInactive) {
    transition_error_ = std::string("Activate: needs an inactive hardware (it is ") +
                        std::string(ToString(lifecycle_)) + ")";
    return TransitionStatus::kError;
  }
  fresh_.fill(false);
  if (const std::string failed = SendSpecialToAll(SpecialCommand::kEnterMotorMode); !failed.empty()) {
    transition_error_ = "Activate: enter-motor-mode could not be sent on" + failed;
    SendSpecialToAll(SpecialCommand::kExitMotorMode);
    awaiting_.fill(false);
    return TransitionStatus::kError;
  }
  const auto all_fresh = [this] { return std::all_of(fresh_.begin(), fresh_.end(), [](bool f) { return f; }); };
  WaitFor(Clock::now() + options_.activate_timeout, all_fresh);
  if (!all_fresh()) {
    std::ostringstream out;
    out << "Activate: no reply to enter-motor-mode within " << options_.activate_timeout.count()
        << " ms from";
    for (int j = 0; j < kNumJoints; ++j) {
      if (fresh_[j]) continue;
      const auto& joint = config_.joints[j];
      out << " " << joint.name << " (bus " << joint.bus << " '" << config_.buses[joint.bus].interface
          << "', motor id " << joint.motor_id << ")";
    }
    out << "; sent exit-motor-mode to all motors";
    transition_error_ = out.str();
    SendSpecialToAll(SpecialCommand::kExitMotorMode);
    awaiting_.fill(false);
    return TransitionStatus::kError;
  }
  missed_.fill(0);
  not_reporting_.fill(false);
  for (auto& bus : buses_) {
    // A stale bus-off from before activation would fault the first cycle.
    bus->cycle_events = kBusEventNone;
  }
  RobotCommand hold;
  for (int j = 0; j < kNumJoints; ++j) {
    hold.joints[j].mode = CommandMode::kOff;
    hold.joints[j].position = state_.joints[j].position;
  }
  lifecycle_ = Lifecycle::kActive;
  if (Write(hold) == CycleStatus::kError) {
    transition_error_ = "Activate: the first command could not be sent: " + last_error();
    SendSpecialToAll(SpecialCommand::kExitMotorMode);
    awaiting_.fill(false);
    lifecycle_ = Lifecycle::kInactive;
    return TransitionStatus::kError;
  }
  transition_error_.clear();
  return TransitionStatus::kOk;
}

TransitionStatus CanHardware::Deactivate() {
  rt_problem_ = static_cast<int>(RtProblem::kNone);
  if (lifecycle_ != Lifecycle::kActive) {
    transition_error_ = std::string("Deactivate: needs an active hardware (it is ") +
                        std::string(ToString(lifecycle_)) + ")";
    return TransitionStatus::kError;
  }
  RobotCommand damp;
  for (int j = 0; j < kNumJoints; ++j) {
    damp.joints[j].mode = CommandMode::kDamping;
    damp.joints[j].position = state_.joints[j].position;
  }
  Write(damp);
  const auto none_awaiting = [this] {
    return std::none_of(awaiting_.begin(), awaiting_.end(), [](bool a) { return a; });
  };
  WaitFor(Clock::now() + config_.reply_timeout, none_awaiting);
  const std::string failed = SendSpecialToAll(SpecialCommand::kExitMotorMode);
  WaitFor(Clock::now() + config_.reply_timeout, none_awaiting);
  lifecycle_ = Lifecycle::kInactive;
  awaiting_.fill(false);
  if (!failed.empty()) {
    transition_error_ = "Deactivate: exit-motor-mode could not be sent on" + failed;
    return TransitionStatus::kError;
  }
  transition_error_.clear();
  return TransitionStatus::kOk;
}

void CanHardware::Drain() {
  for (auto& bus : buses_) DrainBus(*bus);
}

void CanHardware::DrainBus(Bus& bus) {
  for (int round = 0; round < kMaxDrainRounds; ++round) {
    BusEvents events;
    const auto got = bus.socket->Receive(rx_, &events);
    bus.counters.error_frames += events.error_frames;
    bus.counters.events |= events.flags;
    bus.cycle_events |= events.flags;
    if (events.flags & kBusOff) bus.bus_off = true;
    if (events.flags & kRestarted) bus.bus_off = false;
    if (got.status == IoStatus::kDown || got.status == IoStatus::kError) bus.io_failed = true;
    for (std::size_t i = 0; i < got.count; ++i) HandleFrame(bus, rx_[i]);
    if (got.status != IoStatus::kOk || (got.count < rx_.size() && events.error_frames == 0)) return;
  }
}

void CanHardware::HandleFrame(Bus& bus, const CanFrame& frame) {
  ++bus.counters.frames_received;
  if (&bus == imu_bus_ && imu_.Owns(frame)) {
    if (imu_.Feed(frame) == FrameStatus::kOk) {
      ++bus.counters.imu_frames;
    } else {
      ++bus.counters.garbage_frames;
    }
    return;
  }
  const RawReply raw = DecodeReplyRaw(frame, bus.host_id);
  const int j = raw.status == FrameStatus::kOk ? bus.joint_of_motor[raw.motor_id] : -1;
  if (j < 0) {
    ++bus.counters.garbage_frames;
    return;
  }
  const config::JointConfig& joint = config_.joints[j];
  const config::MotorModel& model = config_.motor_models[joint.motor_model];
  const MotorReply reply = ScaleReply(raw, model);
  const double d = joint.direction;
  const double n = model.gear_ratio;
  JointState& s = state_.joints[j];
  s.position = d * reply.position / n + joint.zero_offset;
  s.velocity = d * reply.velocity / n;
  s.torque = d * reply.torque * n;
  s.temperature = reply.temperature;
  motor_faults_[j] = reply.faults;
  awaiting_[j] = false;
  fresh_[j] = true;
  missed_[j] = 0;
  ++bus.counters.replies;
}

void CanHardware::ReportRt(RtProblem problem, int joint, int bus) noexcept {
  rt_joint_.store(joint, std::memory_order_relaxed);
  rt_bus_.store(bus, std::memory_order_relaxed);
  rt_problem_.store(static_cast<int>(problem), std::memory_order_release);
}

CycleStatus CanHardware::Read(RobotState* state) {
  if (lifecycle_ == Lifecycle::kUnconfigured) {
    ReportRt(RtProblem::kNotActive, -1, -1);
    return CycleStatus::kError;
  }
  const bool active = lifecycle_ == Lifecycle::kActive;
  if (active) {
    WaitFor(reply_deadline_, [this] {
      return std::none_of(awaiting_.begin(), awaiting_.end(), [](bool a) { return a; });
    });
  } else {
    Drain();
  }

  CycleStatus status = CycleStatus::kOk;
  const auto worsen = [&status](CycleStatus s) { status = std::max(status, s); };
  for (int j = 0; j < kNumJoints; ++j) {
    if (active && awaiting_[j]) {
      awaiting_[j] = false;
      ++missed_[j];
      ++bus_of_index_[config_.joints[j].bus]->counters.missed_replies;
      if (missed_[j] >= config_.max_missed_replies) not_reporting_[j] = true;
      worsen(CycleStatus::kDegraded);
    }
    JointState& s = state_.joints[j];
    s.faults = motor_faults_[j];
    if (not_reporting_[j]) {
      s = JointState{};
      s.faults = kNotReporting;
      ReportRt(RtProblem::kNotReporting, j, config_.joints[j].bus);
      worsen(CycleStatus::kError);
    } else if (motor_faults_[j] != kJointOk) {
      ReportRt(RtProblem::kMotorFault, j, config_.joints[j].bus);
      worsen(CycleStatus::kError);
    } else if (std::isnan(s.position)) {
      worsen(CycleStatus::kDegraded);
    }
  }
  for (auto& bus : buses_) {
    if (bus->cycle_events == kBusEventNone && !bus->bus_off && !bus->io_failed) continue;
    for (int k = 0; k < bus->num_joints; ++k) state_.joints[bus->joints[k]].faults |= kBusError;
    if (bus->bus_off || (bus->cycle_events & kSeriousBusEvents) != 0 || bus->io_failed) {
      ReportRt(bus->io_failed ? RtProblem::kIo : RtProblem::kBusError, -1, bus->index);
      worsen(CycleStatus::kError);
    } else {
      worsen(CycleStatus::kDegraded);
    }
    bus->cycle_events = kBusEventNone;
    bus->io_failed = false;
  }

  if (imu_.TakeSample(&imu_state_)) {
    imu_age_ = 0;
  } else if (++imu_age_ >= config_.max_missed_replies) {
    imu_state_ = ImuState{};
  }
  state_.imu = imu_state_;
  if (!state_.imu.valid) worsen(CycleStatus::kDegraded);

  state_.stamp = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch());
  *state = state_;
  return status;
}

MotorCommand CanHardware::ToMotor(int j, const JointCommand& command) const {
  const config::JointConfig& joint = config_.joints[j];
  const double d = joint.direction;
  const double n = config_.motor_models[joint.motor_model].gear_ratio;
  MotorCommand m;
  m.position = d * (command.position - joint.zero_offset) * n;
  switch (command.mode) {
    case CommandMode::kOff:
      break;
    case CommandMode::kDamping:
      m.kd = (command.kd > 0.0 ? command.kd : options_.damping_kd) / (n * n);
      break;
    case CommandMode::kTorque:
      m.torque = d * command.torque / n;
      break;
    case CommandMode::kPd:
      m.velocity = d * command.velocity * n;
      m.kp = command.kp / (n * n);
      m.kd = command.kd / (n * n);
      m.torque = d * command.torque / n;
      break;
  }
  return m;
}

CycleStatus CanHardware::Write(const RobotCommand& command) {
  if (lifecycle_ != Lifecycle::kActive) {
    ReportRt(RtProblem::kNotActive, -1, -1);
    return CycleStatus::kError;
  }
  CycleStatus status = CycleStatus::kOk;
  for (auto& bus : buses_) {
    for (int k = 0; k < bus->num_joints; ++k) {
      const int j = bus->joints[k];
      const config::JointConfig& joint = config_.joints[j];
      bus->tx[k] = EncodeCommand(static_cast<std::uint32_t>(joint.motor_id), ToMotor(j, command.joints[j]),
                                 config_.motor_models[joint.motor_model]);
      awaiting_[j] = true;  // a frame the kernel refuses gets no reply: Read counts the miss
    }
    const auto sent = bus->socket->Send(std::span<const CanFrame>(bus->tx.data(), bus->num_joints));
    bus->counters.frames_sent += sent.count;
    if (sent.count < static_cast<std::size_t>(bus->num_joints)) {
      bus->counters.tx_refused += static_cast<std::uint64_t>(bus->num_joints) - sent.count;
      if (sent.status == IoStatus::kDown || sent.status == IoStatus::kError) {
        bus->io_failed = true;
        ReportRt(RtProblem::kIo, -1, bus->index);
        status = CycleStatus::kError;
      } else {
        status = std::max(status, CycleStatus::kDegraded);
      }
    }
  }
  last_command_ = command;
  reply_deadline_ = Clock::now() + config_.reply_timeout;
  return status;
}

const BusCounters& CanHardware::counters(int bus) const {
  if (bus < 0 || bus >= config::kMaxBuses || bus_of_index_[bus] == nullptr) return no_counters_;
  return bus_of_index_[bus]->counters;
}

std::string CanHardware::last_error() const {
  const auto problem = static_cast<RtProblem>(rt_problem_.load(std::memory_order_acquire));
  const int j = rt_joint_.load(std::memory_order_relaxed);
  const int b = rt_bus_.load(std::memory_order_relaxed);
  const auto bus_label = [this](int bus) {
    return "bus " + std::to_string(bus) + " '" + config_.buses[bus].interface + "'";
  };
  switch (problem) {
    case RtProblem::kNone:
      return transition_error_;
    case RtProblem::kNotActive:
      return std::string("Read/Write called while ") + std::string(ToString(lifecycle_)) +
             " (Read needs Configure, Write needs Activate)";
    case RtProblem::kNotReporting:
      return config_.joints[j].name + " (" + bus_label(b) + ", motor id " +
             std::to_string(config_.joints[j].motor_id) + "): no reply for " +
             std::to_string(config_.max_missed_replies) + " successive cycles (max_missed_replies)";
    case RtProblem::kMotorFault:
      return config_.joints[j].name + " (" + bus_label(b) + ", motor id " +
             std::to_string(config_.joints[j].motor_id) + "): the motor reports a fault";
    case RtProblem::kBusError:
      return bus_label(b) + ": bus-off or a controller error (error frames)";
    case RtProblem::kIo:
      return bus_label(b) + ": the socket failed (interface down?)";
  }
  return transition_error_;
}

}  // namespace surefoot::hal::can
