#include "tests/hal_can/fake_motors.h"

#include <utility>

namespace surefoot::hal::can::testing {

FakeMotors::FakeMotors(const std::string& interface, std::uint32_t host_id, config::MotorModel model,
                       ReplyFormat format, int imu_base_id)
    : socket_(interface), host_id_(host_id), model_(std::move(model)), format_(format),
      imu_base_id_(imu_base_id) {}

FakeMotors::~FakeMotors() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void FakeMotors::Add(std::uint8_t id, Motor motor) {
  std::lock_guard lock(mutex_);
  motors_[id].present = true;
  motors_[id].motor = motor;
}

void FakeMotors::Start() {
  running_ = true;
  thread_ = std::thread([this] { Run(); });
}

int FakeMotors::enters(std::uint8_t id) const {
  std::lock_guard lock(mutex_);
  return motors_[id].enters;
}
int FakeMotors::exits(std::uint8_t id) const {
  std::lock_guard lock(mutex_);
  return motors_[id].exits;
}
int FakeMotors::commands(std::uint8_t id) const {
  std::lock_guard lock(mutex_);
  return motors_[id].commands;
}
MotorCommand FakeMotors::last_command(std::uint8_t id) const {
  std::lock_guard lock(mutex_);
  return motors_[id].last;
}

void FakeMotors::Run() {
  std::array<CanFrame, 64> rx{};
  std::array<CanFrame, 64 + kImuFrameCount> tx{};
  std::uint8_t imu_counter = 0;
  while (running_) {
    if (socket_.WaitReadable(std::chrono::milliseconds(5)) != IoStatus::kOk) continue;
    BusEvents events;
    const auto got = socket_.Receive(rx, &events);
    std::size_t n = 0;
    {
      std::lock_guard lock(mutex_);
      for (std::size_t i = 0; i < got.count; ++i) {
        const CanFrame& f = rx[i];
        if (f.extended || f.remote || f.id > 0xFF || !motors_[f.id].present) continue;
        State& m = motors_[f.id];
        const CommandFrame c = DecodeCommand(f, model_);
        if (c.status != FrameStatus::kOk) continue;
        switch (c.special) {
          case SpecialCommand::kEnterMotorMode: m.enabled = true; ++m.enters; break;
          case SpecialCommand::kExitMotorMode: m.enabled = false; ++m.exits; break;
          case SpecialCommand::kSetZero: m.motor.position = 0.0; break;
          case SpecialCommand::kNone: m.last = c.command; ++m.commands; break;
        }
        if (silent_) continue;
        MotorReply r;
        r.position = m.motor.position;
        r.velocity = m.motor.velocity;
        r.torque = m.motor.torque;
        r.voltage = 24.0;
        r.temperature = 40.0;
        tx[n++] = EncodeReply(static_cast<std::uint8_t>(f.id), host_id_, r, model_, format_);
      }
    }
    if (n > 0 && imu_base_id_ >= 0) {
      ImuSample sample;
      sample.quaternion_WB = {0.98, 0.0, 0.2, 0.0};
      sample.accel_B = {0.0, 0.0, 9.81};
      for (const CanFrame& f : EncodeImuSample(sample, imu_counter++, static_cast<std::uint32_t>(imu_base_id_))) {
        tx[n++] = f;
      }
    }
    if (n > 0) socket_.Send(std::span<const CanFrame>(tx.data(), n));
  }
}

}  // namespace surefoot::hal::can::testing
