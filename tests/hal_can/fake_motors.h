#pragma once
// A fake of the motors (and IMU) on one bus, for the hil tests: a thread that speaks the real MIT
// protocol over a SocketCAN interface. Every frame to one of its motors is answered at once with the
// motor's state, as the bgkatz firmware does; special frames change the motor's mode. The real
// emulator (`surefoot-sim emulate`) is a separate program; this one only answers.

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "config/robot_config.h"
#include "hal/can/imu_protocol.h"
#include "hal/can/mit_protocol.h"
#include "hal/can/socket_can.h"

namespace surefoot::hal::can::testing {

class FakeMotors {
 public:
  struct Motor {
    double position = 0.0;  // rad, motor side
    double velocity = 0.0;
    double torque = 0.0;
  };

  /// `imu_base_id` < 0: no IMU frames.
  FakeMotors(const std::string& interface, std::uint32_t host_id, config::MotorModel model,
             ReplyFormat format, int imu_base_id);
  ~FakeMotors();
  FakeMotors(const FakeMotors&) = delete;
  FakeMotors& operator=(const FakeMotors&) = delete;

  /// Before Start.
  void Add(std::uint8_t id, Motor motor);
  void Start();
  /// Stops answering (the bus stays up, the motors are silent).
  void set_silent(bool silent) { silent_ = silent; }

  int enters(std::uint8_t id) const;
  int exits(std::uint8_t id) const;
  int commands(std::uint8_t id) const;
  MotorCommand last_command(std::uint8_t id) const;

 private:
  void Run();

  struct State {
    bool present = false;
    bool enabled = false;
    Motor motor;
    int enters = 0;
    int exits = 0;
    int commands = 0;
    MotorCommand last;
  };
  CanSocket socket_;
  std::uint32_t host_id_;
  config::MotorModel model_;
  ReplyFormat format_;
  int imu_base_id_;
  mutable std::mutex mutex_;
  std::array<State, 256> motors_{};
  std::atomic<bool> silent_{false};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace surefoot::hal::can::testing
