#include "daemon/stand_up_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "model/algorithms.h"

namespace surefoot::daemon {
namespace {

void RequireGain(const char* field, double value) {
  if (value >= 0.0 && std::isfinite(value)) return;
  std::ostringstream message;
  message << "stand_up." << field << " = " << value << " is out of range: >= 0";
  throw std::invalid_argument(message.str());
}

}  // namespace

JointArray CalcStandingGravityTorques(const model::RobotModel& model, const JointArray& q,
                                      double gravity_mps2) {
  model::RobotData data(model);
  model::Configuration config;
  config.q = model::Vector12(q.data());
  model::CalcForwardKinematics(model, config, &data);
  model::CalcFootJacobians(model, config, &data);
  const model::Vector18& h = model::CalcNonlinearEffects(
      model, config, model::Vector18::Zero(), model::Vector3(0.0, 0.0, -gravity_mps2), &data);
  Eigen::Matrix<double, 12, 18> J;  // stacked foot Jacobians, 3 rows per leg
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    J.middleRows<3>(3 * leg) = data.J_WF[static_cast<std::size_t>(leg)];
  }
  // Equilibrium at rest: h = S^T tau + J^T f. The base rows fix f up to internal forces.
  const Eigen::Matrix<double, 6, 12> A = J.leftCols<6>().transpose();
  const model::Vector12 f = A.transpose() * (A * A.transpose()).ldlt().solve(h.head<6>());
  const model::Vector12 tau = h.tail<12>() - J.rightCols<12>().transpose() * f;
  JointArray out{};
  for (int j = 0; j < hal::kNumJoints; ++j) out[static_cast<std::size_t>(j)] = tau[j];
  return out;
}

StandUpController::StandUpController(const config::StandUpConfig& config)
    : kp_(config.kp), kd_(config.kd) {
  RequireGain("kp", config.kp);
  RequireGain("kd", config.kd);
}

bool StandUpController::Start(const hal::RobotState& measured, const JointArray& target,
                              std::chrono::nanoseconds duration, std::chrono::nanoseconds now,
                              const JointArray& torque_from, const JointArray& torque_to) {
  for (const auto& joint : measured.joints) {
    if (!std::isfinite(joint.position)) return false;
  }
  bool at_target = true;
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    from_[i] = measured.joints[i].position;
    at_target = at_target && std::abs(target[i] - from_[i]) < kAlreadyAtTargetRad;
  }
  via_ = from_;
  to_ = target;
  torque_from_ = at_target ? torque_to : torque_from;
  torque_to_ = torque_to;
  start_ = now;
  duration_ = std::max(duration, std::chrono::nanoseconds::zero());
  via_duration_ = std::chrono::nanoseconds::zero();
  return true;
}

bool StandUpController::StartVia(const hal::RobotState& measured, const JointArray& via,
                                 const JointArray& target, std::chrono::nanoseconds duration,
                                 std::chrono::nanoseconds now, const JointArray& torque_from,
                                 const JointArray& torque_to) {
  if (!Start(measured, target, duration, now, torque_from, torque_to)) return false;
  double to_via = 0.0;
  double to_target = 0.0;
  for (std::size_t i = 0; i < from_.size(); ++i) {
    to_via = std::max(to_via, std::abs(via[i] - from_[i]));
    to_target = std::max(to_target, std::abs(target[i] - from_[i]));
  }
  if (to_via < to_target) {
    via_ = via;
    via_duration_ = duration_ / 3;
  }
  return true;
}

void StandUpController::Step(std::chrono::nanoseconds now, hal::RobotCommand* command) const {
  // The segment of the plan at `now`: to the via pose (if any), then to the target.
  const bool to_via = now < start_ + via_duration_;
  const JointArray& a = to_via ? from_ : via_;
  const JointArray& b = to_via ? via_ : to_;
  const std::chrono::nanoseconds start = to_via ? start_ : start_ + via_duration_;
  const std::chrono::nanoseconds duration = to_via ? via_duration_ : duration_ - via_duration_;
  // Quintic blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5: zero speed and acceleration at both
  // ends, so the legs neither jerk at the start nor overshoot at the target.
  double s = 1.0;
  double s_dot = 0.0;  // ds/dt, 1/s
  if (now < start + duration) {
    const double duration_s = std::chrono::duration<double>(duration).count();
    const double tau = std::max(0.0, std::chrono::duration<double>(now - start).count() / duration_s);
    s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    s_dot = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration_s;
  }
  const double s_torque = to_via ? 0.0 : s;
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const auto i = static_cast<std::size_t>(j);
    auto& c = command->joints[i];
    c.mode = hal::CommandMode::kPd;
    c.position = a[i] + s * (b[i] - a[i]);
    c.velocity = s_dot * (b[i] - a[i]);
    c.kp = kp_;
    c.kd = kd_;
    c.torque = torque_from_[i] + s_torque * (torque_to_[i] - torque_from_[i]);
  }
}

}  // namespace surefoot::daemon
