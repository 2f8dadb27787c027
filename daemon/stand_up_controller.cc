#include "daemon/stand_up_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace surefoot::daemon {
namespace {

void RequireGain(const char* field, double value) {
  if (value >= 0.0 && std::isfinite(value)) return;
  std::ostringstream message;
  message << "stand_up." << field << " = " << value << " is out of range: >= 0";
  throw std::invalid_argument(message.str());
}

}  // namespace

StandUpController::StandUpController(const config::StandUpConfig& config)
    : kp_(config.kp), kd_(config.kd) {
  RequireGain("kp", config.kp);
  RequireGain("kd", config.kd);
}

bool StandUpController::Start(const hal::RobotState& measured, const JointArray& target,
                              std::chrono::nanoseconds duration, std::chrono::nanoseconds now) {
  for (const auto& joint : measured.joints) {
    if (!std::isfinite(joint.position)) return false;
  }
  for (int j = 0; j < hal::kNumJoints; ++j) {
    from_[static_cast<std::size_t>(j)] = measured.joints[static_cast<std::size_t>(j)].position;
  }
  to_ = target;
  start_ = now;
  duration_ = std::max(duration, std::chrono::nanoseconds::zero());
  return true;
}

void StandUpController::Step(std::chrono::nanoseconds now, hal::RobotCommand* command) const {
  // Quintic blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5: zero speed and acceleration at both
  // ends, so the legs neither jerk at the start nor overshoot at the target.
  double s = 1.0;
  double s_dot = 0.0;  // ds/dt, 1/s
  if (now < start_ + duration_) {
    const double duration_s = std::chrono::duration<double>(duration_).count();
    const double tau = std::max(0.0, std::chrono::duration<double>(now - start_).count() / duration_s);
    s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    s_dot = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration_s;
  }
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    auto& c = command->joints[i];
    c.mode = hal::CommandMode::kPd;
    c.position = from_[i] + s * (to_[i] - from_[i]);
    c.velocity = s_dot * (to_[i] - from_[i]);
    c.kp = kp_;
    c.kd = kd_;
    c.torque = 0.0;
  }
}

}  // namespace surefoot::daemon
