// Fuzz target: CAN frame decoding (the MIT motor protocol's replies and commands, the IMU's
// frames), with the Aliengo's motor models. Bytes make the frame: id (2 bytes), flags, dlc,
// then the data. A reply refused is all NaN; one accepted has its values inside the model's
// ranges; the IMU assembler never yields a non-finite or non-unit quaternion.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "config/config_loader.h"
#include "hal/can/imu_protocol.h"
#include "hal/can/mit_protocol.h"

namespace {

const surefoot::config::RobotConfig& Robot() {
  static const surefoot::config::RobotConfig robot =
      surefoot::config::LoadRobotConfig(SUREFOOT_SOURCE_DIR "/config/robot.yaml");
  return robot;
}

bool Within(double value, double lower, double upper) {
  return value >= lower - 1e-9 && value <= upper + 1e-9;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surefoot;
  using namespace surefoot::hal::can;
  const config::RobotConfig& robot = Robot();
  static ImuAssembler imu(robot.imu.base_id);
  std::size_t at = 0;
  while (at + 4 <= size) {
    CanFrame frame;
    frame.id = static_cast<std::uint32_t>(data[at] | (data[at + 1] << 8)) & kStandardIdMask;
    frame.extended = (data[at + 2] & 1) != 0;
    frame.remote = (data[at + 2] & 2) != 0;
    frame.dlc = data[at + 3] % 16;  // 9..15 are invalid lengths: must be refused
    at += 4;
    const std::size_t n = std::min<std::size_t>(8, size - at);
    std::memcpy(frame.data.data(), data + at, n);
    at += n;
    for (const config::MotorModel& model : robot.motor_models) {
      const MotorReply reply = DecodeReply(frame, robot.buses[0].host_id, model);
      if (reply.status != FrameStatus::kOk) {
        if (!std::isnan(reply.position) || !std::isnan(reply.velocity) ||
            !std::isnan(reply.torque)) {
          std::abort();
        }
      } else if (!Within(reply.position, model.p_min, model.p_max) ||
                 !Within(reply.velocity, model.v_min, model.v_max) ||
                 !Within(reply.torque, model.t_min, model.t_max)) {
        std::abort();
      }
      const CommandFrame command = DecodeCommand(frame, model);
      if (command.status == FrameStatus::kOk && command.special == SpecialCommand::kNone &&
          !std::isfinite(command.command.kp)) {
        std::abort();
      }
    }
    if (imu.Owns(frame)) imu.Feed(frame);
    hal::ImuState state;
    if (imu.TakeSample(&state)) {
      const auto& q = state.quaternion_WB;
      const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3) std::abort();
    }
  }
  return 0;
}
