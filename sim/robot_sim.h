#pragma once
/// @file
/// The Aliengo as ODE bodies, built from the same RobotModel (URDF) as the controller's model:
/// 13 bodies (trunk, and hip, thigh, calf per leg, each with the fixed links merged into it), 12
/// hinge joints with the URDF's position limits, a sphere per foot with the URDF's radius and the
/// trunk's collision box. Only feet and trunk collide, and only with terrain.
///
/// ODE puts a body's frame at its centre of mass; here every ODE body has the link's orientation
/// and sits at the link's CoM, and the link frame is recovered as X_WLink = X_WBody * (-p_BCm).
///
/// The ground truth (RobotTruth, sim/ground_truth.h) is for evaluation and telemetry only; the
/// controller sees the robot through sim/sensors.h and hal::Hardware.

#include <ode/ode.h>

#include <array>

#include "model/robot_model.h"
#include "sim/ground_truth.h"
#include "sim/world.h"

namespace surefoot::sim {

/// The robot in a World: an identity (non-copyable). The World must outlive it.
class RobotSim {
 public:
  /// Creates the bodies, joints and geoms in `world` at q = 0 and registers a post-step hook
  /// that keeps truth() current. `model` must outlive the RobotSim.
  RobotSim(const model::RobotModel& model, World* world);
  RobotSim(const RobotSim&) = delete;
  RobotSim& operator=(const RobotSim&) = delete;
  ~RobotSim();

  /// Puts the robot at base pose X_WB with joint angles q, every velocity zero (not real-time:
  /// runs forward kinematics).
  void Place(const model::Isometry3& X_WB, const model::Vector12& q);

  /// Adds joint torques (N m, joint order of robot_model.h) for the coming step; call from a
  /// pre-step hook. ODE clears them after each step.
  void AddJointTorques(const model::Vector12& tau);

  /// Dry (Coulomb) friction of a joint, N m >= 0, executed by ODE as a zero-velocity hinge motor
  /// of that maximum torque (stiction without chatter).
  void SetJointCoulombFriction(int joint, double torque_nm);

  const RobotTruth& truth() const { return truth_; }
  const model::RobotModel& model() const { return model_; }
  dBodyID body(int index) const { return bodies_[static_cast<std::size_t>(index)]; }
  dJointID joint(int index) const { return joints_[static_cast<std::size_t>(index)]; }
  dGeomID foot_geom(int leg) const { return feet_[static_cast<std::size_t>(leg)]; }
  dGeomID trunk_geom() const { return trunk_; }
  /// Sum of the ODE body masses, kg (the URDF's total mass).
  double total_mass() const { return total_mass_; }

 private:
  void UpdateTruth(double dt);

  const model::RobotModel& model_;
  World* world_;
  std::array<dBodyID, model::kNumBodies> bodies_{};
  std::array<dJointID, model::kNumJoints> joints_{};
  std::array<dGeomID, model::kNumLegs> feet_{};
  dGeomID trunk_ = nullptr;
  std::array<int, model::kNumLegs> foot_tracked_{};
  int trunk_tracked_ = -1;
  std::array<double, model::kNumJoints> raw_angle_{};  // last dJointGetHingeAngle, for unwrapping
  double total_mass_ = 0.0;
  int post_step_hook_ = 0;
  RobotTruth truth_;
};

}  // namespace surefoot::sim
