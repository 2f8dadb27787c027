#pragma once
/// @file
/// The virtual-Cartesian-impedance whole-body controller (Fahmi 2019, "Passive whole-body
/// control for quadruped robots"; paper Sec. II): one step per rt cycle (250 Hz) from the
/// estimated state and a reference to joint torques.
///
///  1. Desired wrench at the CoM, in W: a virtual spring-damper on the base pose and twist errors
///     (gains config::WbcConfig, per base axis) plus the reference's feed-forward (m a_ref, the
///     composite inertia times the reference angular acceleration) and gravity, less the external
///     wrench the momentum observer estimates (so that the feet take over what a disturbance
///     pushes with).
///  2. Force distribution over the stance feet, a QP (DenseQpSolver):
///         min 1/2 |A f - w_d|^2_S + 1/2 alpha |f - f_ref|^2
///         s.t. per stance foot: f_min <= n.f <= f_max, linearised friction cone,
///     with A the feet's wrench map about the CoM, S the wrench weights, f_ref the reference
///     contact forces (the MPC's, "provided as a bias", weight alpha = force_bias_weight).
///     The friction pyramid is inscribed in the cone (mu / sqrt 2 per tangent), so its forces
///     are always inside the real cone.
///  3. Stance legs: tau_i = h_i - J_i^T f_i (h: the nonlinear effects of the floating-base
///     robot at the estimated state, which carry the legs' own weight; J_i the Jacobian of the
///     contact point, a foot radius below the foot centre, estimation/contact_jacobians.h).
///     Swing legs: a Cartesian impedance on the foot position and velocity (gains per base
///     axis), tau_i = h_i + J_i^T (Kp e_p + Kd e_v), J_i the foot centre's.
///     A stance foot moving faster than stance_release_speed_mps (its ground gave way) gets
///     the swing damping towards zero foot velocity instead of its force.
///  4. Every torque clamped to the URDF effort limit.

#include <array>
#include <limits>

#include "config/controller_config.h"
#include "estimation/estimator.h"
#include "model/algorithms.h"
#include "estimation/leg_vectors.h"
#include "model/robot_model.h"
#include "wbc/qp/dense_qp_solver.h"

namespace surefoot::wbc {

/// Every figure of the WBC is config::WbcConfig (section wbc of config/controller.yaml: gains,
/// normal-force bounds, QP weights, disturbance compensation, torque limit).
/// Throws std::invalid_argument naming the field and value of an out-of-range figure (the
/// loader refuses such files first, with file and line).
void Validate(const config::WbcConfig& config);

/// What the WBC tracks: a plain value that the stand and balance modes (balance_modes.h) and,
/// later, the MPC's policy fill. Everything in W; the base is the trunk origin B.
struct WbcReference {
  model::Vector3 p_WB = model::Vector3::Zero();   ///< base position, m
  model::Vector3 v_WB = model::Vector3::Zero();   ///< base velocity, m/s
  model::Vector3 a_WB = model::Vector3::Zero();   ///< base acceleration feed-forward, m/s^2
  model::Matrix3 R_WB = model::Matrix3::Identity();  ///< base orientation
  model::Vector3 w_WB = model::Vector3::Zero();   ///< base angular velocity, rad/s
  model::Vector3 dw_WB = model::Vector3::Zero();  ///< angular acceleration feed-forward, rad/s^2
  std::array<bool, model::kNumLegs> stance{true, true, true, true};  ///< stance (true) or swing
  /// Reference contact forces (the QP's bias), N; ignored for swing legs.
  estimation::LegVectors f_WF = estimation::ZeroLegVectors();
  /// Per-leg cap of the normal force, N (below WbcConfig::max_normal_force_n it unloads a leg
  /// gradually).
  std::array<double, model::kNumLegs> max_normal_force_n{
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  /// Per-leg floor of the normal force, N (loads a leg that the wrench alone would leave light,
  /// as when a foot is put down or pressed); the QP's lower bound is the larger of this and
  /// min_normal_force_n, capped by the leg's upper bound.
  std::array<double, model::kNumLegs> min_normal_force_n{0.0, 0.0, 0.0, 0.0};
  /// Per-leg weight of f_WF in the QP, added to WbcConfig::force_bias_weight, >= 0 (the probing
  /// foot's envelope force is tracked this way).
  std::array<double, model::kNumLegs> force_tracking_weight{0.0, 0.0, 0.0, 0.0};
  /// Stance feet the state estimator must not take as a fixed support (a foot pressing on ground
  /// that may give way); BalanceModes::planned_stance leaves them out.
  std::array<bool, model::kNumLegs> untrusted_stance{};
  /// Swing foot position and velocity, in W.
  estimation::LegVectors p_WF = estimation::ZeroLegVectors();
  estimation::LegVectors v_WF = estimation::ZeroLegVectors();
};

/// One WBC step's result: a value.
struct WbcOutput {
  model::Vector12 tau = model::Vector12::Zero();  ///< joint torques after clamping, N m
  model::Vector6 wrench_desired_W = model::Vector6::Zero();  ///< (force; torque about CoM), W
  model::Vector6 wrench_compensated_W = model::Vector6::Zero();  ///< observer part subtracted
  model::Vector6 wrench_achieved_W = model::Vector6::Zero();  ///< A f of the QP's forces
  estimation::LegVectors f_WF = estimation::ZeroLegVectors();  ///< distributed contact forces, W, N
  QpStatus qp_status = QpStatus::kOk;
  int qp_iterations = 0;
  int saturated_joints = 0;  ///< joints whose torque was clamped
  /// Stance feet released this cycle: moving faster than wbc.stance_release_speed_mps, braked
  /// by the swing damping instead of pushing their contact force.
  int released_stance_feet = 0;
  int stance_legs = 0;
};

/// The WBC: an identity (non-copyable; holds a reference to the model).
class WholeBodyController {
 public:
  /// Validates `config` (throws std::invalid_argument naming the field). Computes the composite
  /// inertia at the nominal stance (allocates). `model` must outlive the WBC.
  WholeBodyController(const model::RobotModel& model, const config::WbcConfig& config,
                      const model::Vector3& g_W = model::kGravity_W);
  WholeBodyController(const WholeBodyController&) = delete;
  WholeBodyController& operator=(const WholeBodyController&) = delete;

  /// One control step from the estimate to joint torques. If the QP fails, the stance legs keep
  /// the forces of the last successful step (scaled to the current stance) and the status says
  /// why. Real-time safe: no allocation, no exception.
  const WbcOutput& Update(const estimation::EstimatedState& state, const WbcReference& reference);

  const WbcOutput& output() const { return output_; }
  const config::WbcConfig& config() const { return config_; }
  /// Total mass, kg, and composite rotational inertia about the CoM at the nominal stance, in B.
  double mass() const { return mass_; }
  const model::Matrix3& inertia_B() const { return I_B_; }

 private:
  void CalcDesiredWrench(const estimation::EstimatedState& state, const WbcReference& reference);
  bool DistributeForces(const estimation::EstimatedState& state, const WbcReference& reference);

  const model::RobotModel& model_;
  config::WbcConfig config_;
  model::Vector3 g_W_;
  double mass_ = 0.0;
  model::Matrix3 I_B_ = model::Matrix3::Identity();
  model::RobotData data_;
  std::array<model::Matrix3x18, model::kNumLegs> J_WC_{};  // contact-point Jacobians
  model::Vector18 h_ = model::Vector18::Zero();
  DenseQpSolver solver_;
  // QP workspaces, sized for four stance legs; the solver sees their top-left blocks.
  Eigen::Matrix<double, 6, 12> A_ = Eigen::Matrix<double, 6, 12>::Zero();
  Eigen::Matrix<double, 12, 12> H_ = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 1> g_ = Eigen::Matrix<double, 12, 1>::Zero();
  Eigen::Matrix<double, 24, 12> A_in_ = Eigen::Matrix<double, 24, 12>::Zero();
  Eigen::Matrix<double, 24, 1> b_in_ = Eigen::Matrix<double, 24, 1>::Zero();
  Eigen::Matrix<double, 1, 12> A_eq_ = Eigen::Matrix<double, 1, 12>::Zero();  // 0 rows used
  Eigen::Matrix<double, 1, 1> b_eq_ = Eigen::Matrix<double, 1, 1>::Zero();
  std::array<int, model::kNumLegs> stance_legs_{};
  std::array<bool, model::kNumLegs> previous_stance_{};
  std::array<int, 24> warm_start_{};
  int warm_start_size_ = 0;
  WbcOutput output_;
};

}  // namespace surefoot::wbc
