#include "sim/stand_controller.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/algorithms.h"

namespace surefoot::sim {
namespace {

void Require(bool ok, const char* field, double value, const char* range) {
  if (ok) return;
  std::ostringstream message;
  message << "stand controller: stand_up." << field << " = " << value
          << " is out of range (allowed " << range << ")";
  throw std::invalid_argument(message.str());
}

}  // namespace

model::Vector12 CalcStandingGravityTorques(const model::RobotModel& model, const model::Vector12& q,
                                           double gravity_mps2) {
  model::RobotData data(model);
  model::Configuration config;
  config.q = q;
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
  return h.tail<12>() - J.rightCols<12>().transpose() * f;
}

StandController::StandController(const model::RobotModel& model,
                                 const config::StandUpConfig& config,
                                 const model::Vector12& q_nominal, double gravity_mps2)
    : config_(config), q_nominal_(q_nominal) {
  Require(std::isfinite(config_.duration_s) && config_.duration_s > 0.0, "duration_s",
          config_.duration_s, "> 0");
  Require(std::isfinite(config_.kp) && config_.kp >= 0.0, "kp", config_.kp, ">= 0");
  Require(std::isfinite(config_.kd) && config_.kd >= 0.0, "kd", config_.kd, ">= 0");
  tau_gravity_ = CalcStandingGravityTorques(model, q_nominal_, gravity_mps2);
  q_start_ = q_nominal_;
}

void StandController::Reset(const hal::RobotState& state) {
  t_start_ = state.stamp;
  for (int j = 0; j < model::kNumJoints; ++j) {
    const double measured = state.joints[static_cast<std::size_t>(j)].position;
    // A joint that does not report starts at the stance, which is where it is sent anyway.
    q_start_[j] = std::isfinite(measured) ? measured : q_nominal_[j];
  }
  already_standing_ = (q_nominal_ - q_start_).cwiseAbs().maxCoeff() < kAlreadyStandingRad;
}

void StandController::Step(std::chrono::nanoseconds t, const hal::RobotState& /*state*/,
                           hal::RobotCommand* command) {
  const double elapsed = std::chrono::duration<double>(t - t_start_).count();
  const double x = std::clamp(elapsed / config_.duration_s, 0.0, 1.0);
  const double s = x * x * (3.0 - 2.0 * x);
  const double s_dot = 6.0 * x * (1.0 - x) / config_.duration_s;
  command->stamp = t;
  for (int j = 0; j < model::kNumJoints; ++j) {
    hal::JointCommand& joint = command->joints[static_cast<std::size_t>(j)];
    joint.mode = hal::CommandMode::kPd;
    joint.position = q_start_[j] + s * (q_nominal_[j] - q_start_[j]);
    joint.velocity = s_dot * (q_nominal_[j] - q_start_[j]);
    joint.kp = config_.kp;
    joint.kd = config_.kd;
    joint.torque = (already_standing_ ? 1.0 : s) * tau_gravity_[j];
  }
}

}  // namespace surefoot::sim
