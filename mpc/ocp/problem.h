#pragma once
/// @file
/// The optimal control problem as plain data (OCS2's OptimalControlProblem): the centroidal model,
/// the plan (time-varying data), and named cost and constraint terms, each switchable along the
/// horizon. Solvers (mpc/sqp, mpc/to) take it by const reference; the owner may change the plan
/// and switch terms between solves, never during one.
///
/// Per node and per unit time the SQP minimises
///   sum(costs) + sum over inequalities of their relaxed barriers
/// subject to the dynamics and the equalities; an NLP solver may instead take the inequalities'
/// h >= 0 as hard constraints. The final costs are added once at the end of the horizon.

#include <memory>
#include <string_view>
#include <vector>

#include "config/controller_config.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/plan.h"
#include "mpc/ocp/relaxed_barrier.h"
#include "mpc/ocp/term.h"
#include "mpc/ocp/terms.h"

namespace surefoot::mpc {

/// An inequality h >= 0 and the relaxed barrier that makes it a cost. Move-only.
struct SoftConstraint {
  std::unique_ptr<ConstraintTerm> term;
  RelaxedBarrier barrier;
};

/// Term names used by MakeLocomotionProblem (for FindCost & co., never per iteration).
namespace term_names {
inline constexpr std::string_view kStateTracking = "state_tracking";
inline constexpr std::string_view kInputTracking = "input_tracking";
inline constexpr std::string_view kFootPositionTracking = "foot_position_tracking";
inline constexpr std::string_view kFootVelocityTracking = "foot_velocity_tracking";
inline constexpr std::string_view kFinalStateTracking = "final_state_tracking";
inline constexpr std::string_view kStanceFootVelocity = "stance_foot_velocity";
inline constexpr std::string_view kSwingZeroForce = "swing_zero_force";
inline constexpr std::string_view kSwingNormalVelocity = "swing_normal_velocity";
inline constexpr std::string_view kFrictionCone = "friction_cone";
inline constexpr std::string_view kFootPlacement = "foot_placement";
inline constexpr std::string_view kJointPositionLimits = "joint_position_limits";
inline constexpr std::string_view kJointVelocityLimits = "joint_velocity_limits";
inline constexpr std::string_view kContactForceLimits = "contact_force_limits";
inline constexpr std::string_view kSupportPolygon = "support_polygon";
inline constexpr std::string_view kProbingForce = "probing_force";
}  // namespace term_names

/// k_p, 1/s, of the position feedback in the foot velocity constraints (normal direction only:
/// SwingNormalVelocityConstraint, StanceFootVelocityConstraint; OCS2's positionErrorGain). A
/// project value, as MpcConfig has no field for it. Explicit Euler with the velocity constraints
/// alone lands swing feet above the ground (3 cm at the TO's 0.1 s, 3 mm at the MPC's 0.015 s) and
/// lets stance feet creep; the feedback corrects the drift with a time constant of 1 / k_p. What
/// it cannot correct within the last swing step is that step's own Euler error (second-order
/// kinematics, up; the velocity reference sampled at the step's start, down): at 7 1/s the two
/// cancel for the default swing shape at both 0.1 s and 0.05 s (touch-downs within 1 mm; each
/// 1 1/s more or less moves them about 3.5 mm at 0.1 s). Tested by ToStrideTest and
/// SqpSolverTest (feet in stance within 3 mm of the ground).
inline constexpr double kFootPositionErrorGain = 7.0;

/// Move-only plain data (the terms are identities).
struct OptimalControlProblem {
  explicit OptimalControlProblem(CentroidalModel centroidal_model)
      : model(std::move(centroidal_model)) {}

  CentroidalModel model;
  Plan plan;
  std::vector<std::unique_ptr<CostTerm>> costs;        ///< running, integrated over time
  std::vector<std::unique_ptr<CostTerm>> final_costs;  ///< at the end of the horizon
  std::vector<std::unique_ptr<ConstraintTerm>> equalities;  ///< h(x, u) = 0
  std::vector<SoftConstraint> inequalities;                 ///< h(x, u) >= 0

  /// The term of that name, or nullptr.
  CostTerm* FindCost(std::string_view name) const;
  ConstraintTerm* FindEquality(std::string_view name) const;
  ConstraintTerm* FindInequality(std::string_view name) const;
  /// Upper bound of the stacked equality rows at any node (<= ConstraintValues::kMaxRows).
  int max_equality_rows() const;
};

/// The paper's locomotion problem: all terms above with the weights and barrier parameters of
/// `mpc`, joint limits from the robot model; the final cost is the state tracking with Q scaled
/// by `final_cost_duration_s`. Throws std::invalid_argument naming the MpcConfig field, its value
/// and the allowed range when a weight is negative or not finite, r_force or r_joint_velocity is
/// not > 0, a barrier mu or delta is not > 0, the friction coefficient or force limit is not > 0,
/// or the support polygon margin is negative.
OptimalControlProblem MakeLocomotionProblem(const CentroidalModel& model,
                                            const config::MpcConfig& mpc,
                                            double final_cost_duration_s = 1.0);

// ---- evaluation at one node, shared by the solvers (allocation-free) ---------------------------

/// Scratch space of one evaluation thread.
struct NodeWorkspace {
  ConstraintValues constraint;
};

/// Running cost per unit time at a node: active costs plus barriers of active inequalities.
double CalcRunningCost(const OptimalControlProblem& problem, const NodeContext& node,
                       NodeWorkspace* ws);
/// Adds `scale` times the running cost's value, gradient and Gauss-Newton Hessian to *approx.
void AddRunningCostApproximation(const OptimalControlProblem& problem, const NodeContext& node,
                                 double scale, NodeWorkspace* ws, CostApproximation* approx);
/// Final cost (u and the input parts of kin are ignored).
double CalcFinalCost(const OptimalControlProblem& problem, const NodeContext& node);
void AddFinalCostApproximation(const OptimalControlProblem& problem, const NodeContext& node,
                               CostApproximation* approx);
/// The active equalities stacked into *out (rows <= max_equality_rows()).
void CalcEqualityConstraints(const OptimalControlProblem& problem, const NodeContext& node,
                             bool jacobians, NodeWorkspace* ws, ConstraintValues* out);

}  // namespace surefoot::mpc
