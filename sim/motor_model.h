#pragma once
/// @file
/// What a joint's motor and transmission do with a command, at the simulation rate (1 kHz), as the
/// motor driver would: the MIT protocol's PD law kp (q_des - q) + kd (qd_des - qd) + tau_ff, the
/// torque limit and a velocity-torque curve, then joint viscous damping. Coulomb friction is
/// executed by ODE (RobotSim::SetJointCoulombFriction). All functions are real-time safe.

#include "hal/hardware.h"

namespace surefoot::sim {

/// One joint's actuator: a value. Validate() says what is out of range.
///
/// Velocity-torque curve: while the motor drives the joint (torque and velocity of the same sign)
/// the available torque is the full limit up to `full_torque_speed_radps`, then falls linearly to
/// zero at `no_load_speed_radps` (a DC motor's back-EMF line); braking gets the full limit.
struct MotorParams {
  double torque_limit_nm = 35.278;        ///< peak joint torque, > 0 (URDF effort)
  double full_torque_speed_radps = 10.0;  ///< >= 0, < no_load_speed_radps
  double no_load_speed_radps = 30.0;      ///< > full_torque_speed_radps
  double viscous_damping_nm_s = 0.1;      ///< joint damping b (tau -= b qd), >= 0
  double coulomb_friction_nm = 0.3;       ///< dry friction, >= 0
  double damping_kd_nm_s = 2.0;  ///< kd of the damping mode when the command's kd is 0, >= 0
};

/// Throws std::invalid_argument naming `name`'s field, its value and the allowed range.
void Validate(const MotorParams& params, const char* name);

/// The torque the driver asks for: per mode, kOff 0; kDamping -kd qd (kd from the command, or
/// params.damping_kd_nm_s if that is 0); kTorque tau_ff; kPd the PD law above. q, qd: the
/// joint's true angle (rad) and rate (rad/s); the driver's own encoder is taken as exact.
double CalcDriverTorque(const MotorParams& params, const hal::JointCommand& command, double q,
                        double qd);

/// Largest torque magnitude the motor can produce in the direction of `tau` at joint rate qd.
double CalcTorqueLimit(const MotorParams& params, double tau, double qd);

/// `tau` limited to what the motor can produce at joint rate qd (CalcTorqueLimit).
double ClampMotorTorque(const MotorParams& params, double tau, double qd);

/// The motor torque (driver torque, then limits), N m: what the current sensor measures.
double CalcMotorTorque(const MotorParams& params, const hal::JointCommand& command, double q,
                       double qd);

/// The torque that reaches the joint: motor torque minus viscous damping (Coulomb friction acts
/// in ODE on top of this).
double CalcJointTorque(const MotorParams& params, double motor_torque, double qd);

}  // namespace surefoot::sim
