#pragma once
/// @file
/// The Aliengo as ODE bodies, built from the same RobotModel (URDF) as the controller's model:
/// 13 bodies (trunk, and hip, thigh, calf per leg, each with the fixed links merged into it), 12
/// hinge joints with the URDF's position limits, and one ODE geom per `<collision>` element of the
/// URDF (model::RobotModel::collision_shapes: the trunk box, hip cylinders, thigh and calf boxes,
/// foot spheres), on the body its link moves with, at the element's origin.
///
/// What collides: every robot geom with the terrain. Adjacent links (trunk-hip, hip-thigh,
/// thigh-calf, and the calf with its own foot: one body) never collide with each other; their
/// geoms overlap at the joints by design. With WorldConfig::self_collision (the default), links
/// of different legs collide with one another and the trunk collides with every thigh, calf and
/// foot: a real robot's legs cannot pass through each other or its belly, and a leg trapped under
/// a plank or a fall can fold them together. Within one leg the non-adjacent pairs (hip-calf,
/// thigh-foot) are left out: the knee's flexion limit keeps them apart (hip cylinder to foot
/// sphere 1.9 cm, to calf box 3.6 cm, thigh box to foot 4.2 cm at the limit; the hip cylinder is
/// coaxial with the thigh joint, so the thigh angle does not change these). This is done with the geoms'
/// category and collide bits (sim/world.h), so that ODE's space drops the excluded pairs before
/// any narrow-phase test.
///
/// ODE puts a body's frame at its centre of mass; here every ODE body has the link's orientation
/// and sits at the link's CoM, and the link frame is recovered as X_WLink = X_WBody * (-p_BCm).
///
/// The ground truth (RobotTruth, sim/ground_truth.h) is for evaluation and telemetry only; the
/// controller sees the robot through sim/sensors.h and hal::Hardware.

#include <ode/ode.h>

#include <array>
#include <vector>

#include "model/robot_model.h"
#include "sim/ground_truth.h"
#include "sim/world.h"

namespace surefoot::sim {

class Terrain;

/// The robot in a World: an identity (non-copyable). The World must outlive it.
class RobotSim {
 public:
  /// Creates the bodies, joints and geoms in `world` at q = 0 and registers a post-step hook
  /// that keeps truth() current. `model` must outlive the RobotSim. Aborts if the model has no
  /// sphere collision on a foot link (RobotModel guarantees one).
  RobotSim(const model::RobotModel& model, World* world);
  RobotSim(const RobotSim&) = delete;
  RobotSim& operator=(const RobotSim&) = delete;
  ~RobotSim();

  /// The terrain whose planks truth().plank_on_leg reports (nullptr: none). `terrain` must
  /// outlive the RobotSim or be reset to nullptr first.
  void SetTerrain(const Terrain* terrain) { terrain_ = terrain; }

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
  /// The trunk's first collision geom (nullptr if the URDF gives the trunk none).
  dGeomID trunk_geom() const { return trunk_; }
  /// The geoms of one leg part (a link may have several `<collision>` elements).
  std::vector<dGeomID> part_geoms(int leg, LegPart part) const;
  /// Every robot geom, in the order of model().collision_shapes().
  std::vector<dGeomID> geoms() const;
  /// Sum of the ODE body masses, kg (the URDF's total mass).
  double total_mass() const { return total_mass_; }

 private:
  struct Geom {
    dGeomID geom = nullptr;
    int leg = -1;  // -1: the trunk
    LegPart part = LegPart::kFoot;
    int tracked = -1;
  };
  void UpdateTruth(double dt);
  void UpdatePlanksOnLegs();

  const model::RobotModel& model_;
  World* world_;
  const Terrain* terrain_ = nullptr;
  std::array<dBodyID, model::kNumBodies> bodies_{};
  std::array<dJointID, model::kNumJoints> joints_{};
  std::vector<Geom> geoms_;
  std::vector<int> geom_of_tracked_;  // World tracked index -> index into geoms_, -1: not ours
  std::array<dGeomID, model::kNumLegs> feet_{};
  dGeomID trunk_ = nullptr;
  std::array<double, model::kNumJoints> raw_angle_{};  // last dJointGetHingeAngle, for unwrapping
  double total_mass_ = 0.0;
  int post_step_hook_ = 0;
  RobotTruth truth_;
};

}  // namespace surefoot::sim
