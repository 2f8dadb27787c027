#include "sim/motor_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::sim {
namespace {

void Require(bool ok, const char* name, const char* field, double value, const char* range) {
  if (ok) return;
  std::ostringstream message;
  message << "motor " << name << ": " << field << " = " << value << " is out of range (allowed "
          << range << ")";
  throw std::invalid_argument(message.str());
}

}  // namespace

void Validate(const MotorParams& p, const char* name) {
  Require(std::isfinite(p.torque_limit_nm) && p.torque_limit_nm > 0.0, name, "torque_limit_nm",
          p.torque_limit_nm, "> 0");
  Require(std::isfinite(p.no_load_speed_radps) && p.no_load_speed_radps > 0.0, name,
          "no_load_speed_radps", p.no_load_speed_radps, "> 0");
  Require(p.full_torque_speed_radps >= 0.0 && p.full_torque_speed_radps < p.no_load_speed_radps,
          name, "full_torque_speed_radps", p.full_torque_speed_radps, "0 .. no_load_speed_radps");
  Require(std::isfinite(p.viscous_damping_nm_s) && p.viscous_damping_nm_s >= 0.0, name,
          "viscous_damping_nm_s", p.viscous_damping_nm_s, ">= 0");
  Require(std::isfinite(p.coulomb_friction_nm) && p.coulomb_friction_nm >= 0.0, name,
          "coulomb_friction_nm", p.coulomb_friction_nm, ">= 0");
  Require(std::isfinite(p.damping_kd_nm_s) && p.damping_kd_nm_s >= 0.0, name, "damping_kd_nm_s",
          p.damping_kd_nm_s, ">= 0");
}

double CalcDriverTorque(const MotorParams& params, const hal::JointCommand& command, double q,
                        double qd) {
  switch (command.mode) {
    case hal::CommandMode::kOff:
      return 0.0;
    case hal::CommandMode::kDamping:
      return -(command.kd > 0.0 ? command.kd : params.damping_kd_nm_s) * qd;
    case hal::CommandMode::kTorque:
      return command.torque;
    case hal::CommandMode::kPd:
      return command.kp * (command.position - q) + command.kd * (command.velocity - qd) +
             command.torque;
  }
  return 0.0;
}

double CalcTorqueLimit(const MotorParams& params, double tau, double qd) {
  const bool driving = tau * qd > 0.0;
  const double speed = std::abs(qd);
  if (!driving || speed <= params.full_torque_speed_radps) return params.torque_limit_nm;
  const double fraction = (params.no_load_speed_radps - speed) /
                          (params.no_load_speed_radps - params.full_torque_speed_radps);
  return params.torque_limit_nm * std::clamp(fraction, 0.0, 1.0);
}

double ClampMotorTorque(const MotorParams& params, double tau, double qd) {
  const double limit = CalcTorqueLimit(params, tau, qd);
  return std::clamp(tau, -limit, limit);
}

double CalcMotorTorque(const MotorParams& params, const hal::JointCommand& command, double q,
                       double qd) {
  return ClampMotorTorque(params, CalcDriverTorque(params, command, q, qd), qd);
}

double CalcJointTorque(const MotorParams& params, double motor_torque, double qd) {
  return motor_torque - params.viscous_damping_nm_s * qd;
}

}  // namespace surefoot::sim
