// Fuzz target: the validation of DDS commands (daemon::CommandValidator), on commands whose every
// field comes from the input (kind, session, sequence, stamp, writer, walk numbers including NaN,
// infinities and huge values), in every mode, with and without a position estimate. A verdict
// must refuse with a text, or accept a command whose numbers are finite and in range (a unit
// direction, a speed in the limits, a target within reach of a known position).

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "daemon/command_validator.h"

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <typename T>
  T Take() {
    T value{};
    const std::size_t n = std::min(sizeof(T), size_ - at_);
    std::memcpy(&value, data_ + at_, n);
    at_ += n;
    return value;
  }
  // A double that is often special.
  double Number() {
    switch (Take<std::uint8_t>() % 8) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return -1e300;
      case 3: return static_cast<double>(Take<std::int8_t>()) / 100.0;
      default: return Take<double>();
    }
  }
  bool empty() const { return at_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surefoot::daemon;
  CommandLimits limits;
  limits.max_sessions = 8;
  limits.max_sessions_per_writer = 2;
  limits.min_speed = 0.02;
  limits.max_speed = 0.03;
  limits.probing = (size % 2) == 0;
  CommandValidator validator(limits);
  Bytes bytes(data, size);
  std::int64_t now_ns = 1'700'000'000'000'000'000;
  while (!bytes.empty()) {
    CommandRequest command;
    command.session = bytes.Take<std::uint8_t>() % 16;
    command.sequence_number = bytes.Take<std::uint8_t>();
    command.stamp_ns = now_ns - static_cast<std::int64_t>(bytes.Take<std::int16_t>()) * 10'000'000;
    command.writer = bytes.Take<std::uint8_t>() % 4;
    command.kind = bytes.Take<std::int8_t>() % 9;
    command.walk.probe = (bytes.Take<std::uint8_t>() & 1) != 0;
    command.walk.use_map = (bytes.Take<std::uint8_t>() & 1) != 0;
    command.walk.goal = static_cast<GoalKind>(bytes.Take<std::uint8_t>() % 3);
    command.walk.direction_B = {bytes.Number(), bytes.Number()};
    command.walk.target_W = {bytes.Number(), bytes.Number()};
    command.walk.speed = bytes.Number();
    command.walk.yaw_rate = bytes.Number();
    RobotContext robot;
    robot.now_ns = now_ns;
    robot.mode = static_cast<OperatorMode>(bytes.Take<std::uint8_t>() % kNumOperatorModes);
    robot.p_WB = {bytes.Number(), bytes.Number()};
    now_ns += static_cast<std::int64_t>(bytes.Take<std::uint8_t>()) * 5'000'000;
    const Verdict verdict = validator.Validate(command, robot);
    if (!verdict.accepted) {
      if (verdict.text.empty() || verdict.reason == RefusalReason::kNone) std::abort();
      continue;
    }
    const ValidatedCommand& accepted = verdict.command;
    if (command.kind < 0 || command.kind >= kNumCommandKinds) std::abort();
    if (!IsAllowed(accepted.kind, robot.mode)) std::abort();
    if (accepted.kind == CommandKind::kWalk) {
      const WalkRequest& walk = accepted.walk;
      if (!(walk.speed >= limits.min_speed && walk.speed <= limits.max_speed)) std::abort();
      if (!limits.probing && walk.probe) std::abort();
      if (walk.goal == GoalKind::kDirection) {
        const double norm = std::hypot(walk.direction_B[0], walk.direction_B[1]);
        if (!(std::abs(norm - 1.0) < 1e-9)) std::abort();
      } else {
        if (!std::isfinite(robot.p_WB[0]) || !std::isfinite(robot.p_WB[1])) std::abort();
        const double distance = std::hypot(walk.target_W[0] - robot.p_WB[0],
                                           walk.target_W[1] - robot.p_WB[1]);
        if (!(distance <= limits.max_target_distance)) std::abort();
      }
    }
  }
  return 0;
}
