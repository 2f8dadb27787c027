#pragma once
/// @file
/// The Aliengo's rigid-body model, loaded once from a URDF (urdfdom), and the workspace that the
/// algorithms in model/algorithms.h write into (the Model/Data split of Pinocchio).
///
/// Conventions used everywhere in Surefoot:
/// - Leg order FR, FL, RR, RL (index 0..3), the order of Unitree's SDK motor arrays; joints per leg
///   hip (ab/ad, x axis), thigh (y axis), calf (knee, y axis). Joint index = 3 * leg + joint.
/// - Frames: W world (z up), B base (= URDF `trunk`, x forward, y left, z up), F foot centre.
///   `p_WF` is the position of F in W, `X_WB` the pose of B in W, `R_WB` its rotation.
/// - Generalized velocity v in R^18 = (v_B, w_B, qd): the base's linear velocity of its origin and
///   its angular velocity, both expressed in B (Pinocchio's free-flyer convention), then the 12
///   joint rates. Generalized forces are dual to v (a base wrench in B, then joint torques).
/// - Spatial vectors are ordered (linear; angular) like v: a motion is (v; w), a force (f; n).
/// - SI units throughout.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace surefoot::model {

inline constexpr int kNumLegs = 4;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kNumJoints = kNumLegs * kJointsPerLeg;  // 12
inline constexpr int kNumDofs = 6 + kNumJoints;              // 18, floating base first
/// Bodies of the dynamic tree after fixed links (rotors, foot, IMU) are merged into their parents:
/// 0 = base, then per leg hip, thigh, calf at 1 + 3 * leg + joint.
inline constexpr int kNumBodies = 1 + kNumJoints;  // 13

enum class Leg : std::uint8_t { kFR = 0, kFL = 1, kRR = 2, kRL = 3 };
enum class LegJoint : std::uint8_t { kHip = 0, kThigh = 1, kCalf = 2 };

/// "FR", "FL", "RR", "RL". Precondition: 0 <= leg < 4 (aborts otherwise).
std::string_view LegName(int leg);
/// "FR_hip_joint" ... "RL_calf_joint", the URDF names, in Surefoot's joint order.
/// Precondition: 0 <= joint < 12 (aborts otherwise).
std::string_view JointName(int joint);
constexpr int JointIndex(int leg, int joint_in_leg) { return kJointsPerLeg * leg + joint_in_leg; }
constexpr int BodyIndex(int leg, int joint_in_leg) { return 1 + JointIndex(leg, joint_in_leg); }

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Vector18 = Eigen::Matrix<double, 18, 1>;
using Matrix18 = Eigen::Matrix<double, 18, 18>;
using Matrix3x18 = Eigen::Matrix<double, 3, 18>;
using Matrix6x18 = Eigen::Matrix<double, 6, 18>;
using Isometry3 = Eigen::Isometry3d;

/// Mass properties of one body: a value.
struct SpatialInertia {
  double mass = 0.0;                ///< kg
  Vector3 p_BCm = Vector3::Zero();  ///< centre of mass in the body frame, m
  Matrix3 I_BCm = Matrix3::Zero();  ///< rotational inertia about the CoM, in the body frame, kg m^2
};

/// Position, velocity and effort limits of one joint: a value. A continuous URDF joint has
/// lower = -inf and upper = +inf.
struct JointLimits {
  double lower = 0.0;     ///< rad
  double upper = 0.0;     ///< rad
  double velocity = 0.0;  ///< rad/s (magnitude)
  double effort = 0.0;    ///< N m (magnitude)
};

/// One body of the dynamic tree: a value.
struct Body {
  std::string name;        ///< URDF link name (the moving link; merged fixed links listed below)
  std::string joint_name;  ///< URDF joint that moves it ("" for the base)
  int parent = -1;         ///< index of the parent body, -1 for the base
  Isometry3 X_PJ = Isometry3::Identity();  ///< joint frame (= body frame) in the parent body frame at q = 0
  Vector3 axis_J = Vector3::UnitX();       ///< unit joint axis in the joint (= body) frame
  SpatialInertia inertia;  ///< the link plus every fixed link merged into it
  Matrix6 I_spatial = Matrix6::Zero();  ///< the same as a 6x6 spatial inertia about the body origin
  std::string merged;      ///< names of the merged fixed links, comma separated (for reports)
};

/// The kinematic figures of one leg that the analytic IK relies on (validated at load): hip axis
/// x through p_BHip; thigh joint at (0, hip_to_thigh_y, 0) in the hip frame, axis y; calf joint at
/// (0, 0, -thigh_length) in the thigh frame, axis y; foot at (0, 0, -calf_length) in the calf frame.
struct LegGeometry {
  Vector3 p_BHip = Vector3::Zero();  ///< m, in B
  double hip_to_thigh_y = 0.0;       ///< m, signed (+ left legs)
  double thigh_length = 0.0;         ///< m
  double calf_length = 0.0;          ///< m
};

/// One `<collision>` element of the URDF, carried by the body its link moves with (a fixed link's
/// collisions go to the body it is merged into): a value. For the simulator's contact geometry.
struct CollisionShape {
  enum class Type : std::uint8_t { kBox, kSphere, kCylinder };
  Type type = Type::kBox;
  int body = 0;      ///< index of the body (0 base, 1 + 3 leg + joint)
  std::string link;  ///< URDF link that declares it (e.g. "FR_foot" on the FR calf body)
  /// The shape's frame in the body frame. Box: centred, edges along its axes; sphere: centred;
  /// cylinder: centred, axis along its z (the URDF's conventions).
  Isometry3 X_BodyShape = Isometry3::Identity();
  /// m. Box: edge lengths (x, y, z); sphere: (radius, 0, 0); cylinder: (radius, length, 0).
  Vector3 size = Vector3::Zero();
};

/// The immutable model of the quadruped: a value (copyable), never modified after Load*.
class RobotModel {
 public:
  /// Parses the URDF at `path`. Throws std::runtime_error naming the file and the problem (link or
  /// joint, value) when the file is missing or malformed, or when it is not an Aliengo-like
  /// quadruped: a tree with a base link `trunk` (or the URDF root), twelve revolute/continuous leg
  /// joints with Surefoot's names and the leg geometry of LegGeometry, every moving link with a
  /// finite, positive-mass, positive-definite inertial, and a foot link `<LEG>_foot` per leg, fixed
  /// to its calf, with a sphere collision; every `<collision>` a box, sphere or cylinder with
  /// finite sizes > 0 and a finite origin (meshes are refused). Not real-time; serialised internally (urdfdom reports
  /// through a process-wide console_bridge handler, which is borrowed while parsing).
  static RobotModel LoadFromFile(const std::filesystem::path& path);
  /// The same from URDF text; `source` names it in error messages.
  static RobotModel LoadFromString(std::string_view urdf_xml, std::string_view source);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::array<Body, kNumBodies>& bodies() const { return bodies_; }
  const Body& body(int index) const { return bodies_[static_cast<std::size_t>(index)]; }
  const JointLimits& joint_limits(int joint) const { return limits_[static_cast<std::size_t>(joint)]; }
  /// Foot centre in the calf body frame of `leg`.
  const Vector3& p_CalfFoot(int leg) const { return p_calf_foot_[static_cast<std::size_t>(leg)]; }
  const LegGeometry& leg_geometry(int leg) const { return legs_[static_cast<std::size_t>(leg)]; }
  /// Foot contact sphere radius, m.
  double foot_radius() const { return foot_radius_; }
  /// Trunk collision box (length x, width y, height z), m, centred at `p_BTrunkBox`; zero when the
  /// base link has no box collision.
  const Vector3& trunk_box_size() const { return trunk_box_size_; }
  const Vector3& p_BTrunkBox() const { return p_b_trunk_box_; }
  /// Every `<collision>` of every link, in the URDF's depth-first link order from the root.
  const std::vector<CollisionShape>& collision_shapes() const { return collision_shapes_; }
  /// Sum of all URDF masses, kg.
  double total_mass() const { return total_mass_; }
  /// Hip (ab/ad joint) origin of `leg` in B.
  Vector3 p_BHip(int leg) const { return body(BodyIndex(leg, 0)).X_PJ.translation(); }

 private:
  RobotModel() = default;
  friend class RobotModelBuilder;

  std::string name_;
  std::string source_;
  std::array<Body, kNumBodies> bodies_{};
  std::array<JointLimits, kNumJoints> limits_{};
  std::array<Vector3, kNumLegs> p_calf_foot_{};
  std::array<LegGeometry, kNumLegs> legs_{};
  double foot_radius_ = 0.0;
  Vector3 trunk_box_size_ = Vector3::Zero();
  Vector3 p_b_trunk_box_ = Vector3::Zero();
  std::vector<CollisionShape> collision_shapes_;
  double total_mass_ = 0.0;
};

/// The mutable workspace of the model algorithms, sized once from the model: a value, one per
/// thread. An algorithm fills the fields its documentation names; nothing here allocates after
/// construction. Values are meaningful only after the algorithm that writes them has run.
struct RobotData {
  explicit RobotData(const RobotModel& model);

  // Written by CalcForwardKinematics.
  std::array<Isometry3, kNumBodies> X_WBody;   ///< pose of each body in W
  std::array<Isometry3, kNumBodies> X_BBody;   ///< pose of each body in the base frame B
  std::array<Vector3, kNumLegs> p_WF;          ///< foot centres in W
  std::array<Vector3, kNumLegs> p_BF;          ///< foot centres in B
  // Written by CalcFootJacobians (needs forward kinematics).
  std::array<Matrix3, kNumLegs> J_BF_leg;      ///< d p_BF / d q_leg, 3x3, in B
  std::array<Matrix3x18, kNumLegs> J_WF;       ///< d p_WF / d v (floating base), 3x18, in W
  // Written by CalcMassMatrix (CRBA): joint-space inertia, both triangles filled.
  Matrix18 M;
  // Written by CalcInverseDynamics / CalcNonlinearEffects (RNEA): generalized forces.
  Vector18 tau;
  // Written by CalcCenterOfMass and CalcCentroidalMomentumMatrix.
  Vector3 p_WCm;                ///< total CoM in W
  // Written by CalcCentroidalMomentumMatrix: h_G = A_G v, (linear; angular about the CoM) in W.
  Matrix6x18 A_G;

  // Scratch for the recursions (spatial quantities per body, in body coordinates); not results.
  std::array<Isometry3, kNumBodies> scratch_X_PBody;  ///< pose of each body in its parent at q
  std::array<Vector6, kNumBodies> scratch_v;   ///< body velocities
  std::array<Vector6, kNumBodies> scratch_a;   ///< body accelerations (gravity included)
  std::array<Vector6, kNumBodies> scratch_f;   ///< forces transmitted by each joint
  std::array<Matrix6, kNumBodies> scratch_Ic;  ///< composite inertias of the subtrees
  std::array<Vector6, kNumBodies> scratch_S;   ///< joint motion subspace per body, in the body frame
};

}  // namespace surefoot::model
