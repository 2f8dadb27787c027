#include "mpc/ocp/problem.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace surefoot::mpc {
namespace {

[[noreturn]] void ThrowField(const std::string& field, double value, const char* allowed) {
  std::ostringstream msg;
  msg << "MpcConfig." << field << " = " << value << " is out of range (allowed: " << allowed << ")";
  throw std::invalid_argument(msg.str());
}

void CheckWeight(const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) ThrowField(field, value, ">= 0, finite");
}

void CheckPositive(const std::string& field, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) ThrowField(field, value, "> 0, finite");
}

void CheckBarrier(const std::string& field, const config::BarrierParams& b) {
  CheckPositive(field + ".mu", b.mu);
  CheckPositive(field + ".delta", b.delta);
}

void ValidateMpcConfig(const config::MpcConfig& mpc) {
  for (std::size_t i = 0; i < 6; ++i) {
    CheckWeight("q_momentum[" + std::to_string(i) + "]", mpc.q_momentum[i]);
    CheckWeight("q_base[" + std::to_string(i) + "]", mpc.q_base[i]);
  }
  CheckWeight("q_joint", mpc.q_joint);
  CheckPositive("r_force", mpc.r_force);
  CheckPositive("r_joint_velocity", mpc.r_joint_velocity);
  CheckWeight("w_foot_position", mpc.w_foot_position);
  CheckWeight("w_foot_velocity", mpc.w_foot_velocity);
  CheckPositive("friction_coefficient", mpc.friction_coefficient);
  CheckPositive("max_normal_force_n", mpc.max_normal_force_n);
  if (!std::isfinite(mpc.support_polygon_margin_m) || mpc.support_polygon_margin_m < 0.0) {
    ThrowField("support_polygon_margin_m", mpc.support_polygon_margin_m, ">= 0, finite");
  }
  CheckBarrier("friction_cone", mpc.friction_cone);
  CheckBarrier("foot_placement", mpc.foot_placement);
  CheckBarrier("joint_position_limits", mpc.joint_position_limits);
  CheckBarrier("joint_velocity_limits", mpc.joint_velocity_limits);
  CheckBarrier("contact_force_limits", mpc.contact_force_limits);
  CheckBarrier("support_polygon", mpc.support_polygon);
  CheckBarrier("probing_force", mpc.probing_force);
}

template <typename Term>
Term* FindByName(const std::vector<std::unique_ptr<Term>>& terms, std::string_view name) {
  for (const auto& t : terms) {
    if (t->name() == name) return t.get();
  }
  return nullptr;
}

// Regularisation of the friction cone's apex, N^2: OCS2's value, a 5 N tangential offset at zero
// force, which also asks stance feet for about 10 N of normal force.
constexpr double kFrictionConeRegularization = 25.0;

}  // namespace

CostTerm* OptimalControlProblem::FindCost(std::string_view name) const {
  CostTerm* t = FindByName(costs, name);
  return t != nullptr ? t : FindByName(final_costs, name);
}

ConstraintTerm* OptimalControlProblem::FindEquality(std::string_view name) const {
  return FindByName(equalities, name);
}

ConstraintTerm* OptimalControlProblem::FindInequality(std::string_view name) const {
  for (const auto& s : inequalities) {
    if (s.term->name() == name) return s.term.get();
  }
  return nullptr;
}

int OptimalControlProblem::max_equality_rows() const {
  int n = 0;
  for (const auto& e : equalities) n += e->max_rows();
  return n;
}

OptimalControlProblem MakeLocomotionProblem(const CentroidalModel& model,
                                            const config::MpcConfig& mpc,
                                            double final_cost_duration_s) {
  ValidateMpcConfig(mpc);
  if (!std::isfinite(final_cost_duration_s) || final_cost_duration_s < 0.0) {
    std::ostringstream msg;
    msg << "MakeLocomotionProblem: final cost duration " << final_cost_duration_s
        << " s is out of range (allowed: >= 0, finite)";
    throw std::invalid_argument(msg.str());
  }
  OptimalControlProblem problem(model);
  StateVector q = StateVector::Zero();
  for (int i = 0; i < 6; ++i) {
    q(idx::kLinearMomentum + i) = mpc.q_momentum[static_cast<std::size_t>(i)];
    q(idx::kBasePosition + i) = mpc.q_base[static_cast<std::size_t>(i)];
  }
  q.segment<12>(idx::kJoints).setConstant(mpc.q_joint);
  InputVector r;
  r.segment<12>(idx::kForces).setConstant(mpc.r_force);
  r.segment<12>(idx::kJointVelocities).setConstant(mpc.r_joint_velocity);

  namespace n = term_names;
  problem.costs.push_back(std::make_unique<StateTrackingCost>(std::string(n::kStateTracking), q));
  problem.costs.push_back(std::make_unique<InputTrackingCost>(std::string(n::kInputTracking), r));
  problem.costs.push_back(
      std::make_unique<FootPositionTrackingCost>(std::string(n::kFootPositionTracking), mpc.w_foot_position));
  problem.costs.push_back(
      std::make_unique<FootVelocityTrackingCost>(std::string(n::kFootVelocityTracking), mpc.w_foot_velocity));
  problem.final_costs.push_back(std::make_unique<StateTrackingCost>(
      std::string(n::kFinalStateTracking), final_cost_duration_s * q));

  problem.equalities.push_back(
      std::make_unique<StanceFootVelocityConstraint>(std::string(n::kStanceFootVelocity),
                                                     kFootPositionErrorGain));
  problem.equalities.push_back(std::make_unique<SwingZeroForceConstraint>(std::string(n::kSwingZeroForce)));
  problem.equalities.push_back(
      std::make_unique<SwingNormalVelocityConstraint>(std::string(n::kSwingNormalVelocity),
                                                      kFootPositionErrorGain));

  Vector12 lower, upper, v_max;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 12; ++j) {
    const model::JointLimits& lim = model.robot().joint_limits(j);
    const bool has_range = std::isfinite(lim.lower) && std::isfinite(lim.upper) && lim.upper > lim.lower;
    lower(j) = has_range ? lim.lower : -kInf;
    upper(j) = has_range ? lim.upper : kInf;
    v_max(j) = (std::isfinite(lim.velocity) && lim.velocity > 0.0) ? lim.velocity : kInf;
  }
  auto add = [&problem](std::unique_ptr<ConstraintTerm> term, const config::BarrierParams& params) {
    problem.inequalities.push_back(SoftConstraint{std::move(term), RelaxedBarrier(params)});
  };
  add(std::make_unique<FrictionConeConstraint>(std::string(n::kFrictionCone), mpc.friction_coefficient,
                                               kFrictionConeRegularization),
      mpc.friction_cone);
  add(std::make_unique<FootPlacementConstraint>(std::string(n::kFootPlacement)), mpc.foot_placement);
  add(std::make_unique<JointPositionLimitConstraint>(std::string(n::kJointPositionLimits), lower, upper),
      mpc.joint_position_limits);
  add(std::make_unique<JointVelocityLimitConstraint>(std::string(n::kJointVelocityLimits), v_max),
      mpc.joint_velocity_limits);
  add(std::make_unique<ContactForceLimitConstraint>(std::string(n::kContactForceLimits),
                                                    mpc.max_normal_force_n),
      mpc.contact_force_limits);
  add(std::make_unique<SupportPolygonConstraint>(std::string(n::kSupportPolygon),
                                                 mpc.support_polygon_margin_m),
      mpc.support_polygon);
  add(std::make_unique<ProbingForceConstraint>(std::string(n::kProbingForce)), mpc.probing_force);
  return problem;
}

double CalcRunningCost(const OptimalControlProblem& problem, const NodeContext& node,
                       NodeWorkspace* ws) {
  const double t = node.params.t;
  double v = 0.0;
  for (const auto& c : problem.costs) {
    if (c->activity().IsActiveAt(t)) v += c->CalcValue(node);
  }
  for (const auto& s : problem.inequalities) {
    if (s.term->activity().IsActiveAt(t)) v += s.term->CalcBarrierValue(node, s.barrier, 1.0, &ws->constraint);
  }
  return v;
}

void AddRunningCostApproximation(const OptimalControlProblem& problem, const NodeContext& node,
                                 double scale, NodeWorkspace* ws, CostApproximation* approx) {
  const double t = node.params.t;
  for (const auto& c : problem.costs) {
    if (c->activity().IsActiveAt(t)) c->AddQuadraticApproximation(node, scale, approx);
  }
  for (const auto& s : problem.inequalities) {
    if (s.term->activity().IsActiveAt(t)) {
      s.term->AddBarrierApproximation(node, s.barrier, scale, &ws->constraint, approx);
    }
  }
}

double CalcFinalCost(const OptimalControlProblem& problem, const NodeContext& node) {
  double v = 0.0;
  for (const auto& c : problem.final_costs) {
    if (c->activity().IsActiveAt(node.params.t)) v += c->CalcValue(node);
  }
  return v;
}

void AddFinalCostApproximation(const OptimalControlProblem& problem, const NodeContext& node,
                               CostApproximation* approx) {
  for (const auto& c : problem.final_costs) {
    if (c->activity().IsActiveAt(node.params.t)) c->AddQuadraticApproximation(node, 1.0, approx);
  }
}

void CalcEqualityConstraints(const OptimalControlProblem& problem, const NodeContext& node,
                             bool jacobians, NodeWorkspace* ws, ConstraintValues* out) {
  int rows = 0;
  for (const auto& e : problem.equalities) {
    if (!e->activity().IsActiveAt(node.params.t)) continue;
    ConstraintValues& c = ws->constraint;
    e->Calc(node, jacobians, &c);
    if (c.rows == 0) continue;
    // More stacked rows than the fixed capacity is a programming error in the term set.
    if (rows + c.rows > ConstraintValues::kMaxRows) std::abort();
    out->value.segment(rows, c.rows) = c.value.head(c.rows);
    if (jacobians) {
      out->dhdx.middleRows(rows, c.rows) = c.dhdx.topRows(c.rows);
      out->dhdu.middleRows(rows, c.rows) = c.dhdu.topRows(c.rows);
    }
    rows += c.rows;
  }
  out->rows = rows;
}

}  // namespace surefoot::mpc
