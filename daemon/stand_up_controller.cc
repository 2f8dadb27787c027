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
  to_ = target;
  torque_from_ = at_target ? torque_to : torque_from;
  torque_to_ = torque_to;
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
    c.torque = torque_from_[i] + s * (torque_to_[i] - torque_from_[i]);
  }
}

}  // namespace surefoot::daemon
