#include "probing/probing_walker.h"

#include <algorithm>
#include <cmath>

#include "model/algorithms.h"

namespace surefoot::probing {

ProbingGeometry MakeProbingGeometry(const mpc::CentroidalModel& model) {
  ProbingGeometry g;
  const model::Vector12 q = model::NominalStanceJoints();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    mpc::Matrix3 J;
    model.leg(leg).Calc(q.segment<3>(3 * leg), &g.p_BF_nominal[static_cast<std::size_t>(leg)], &J);
  }
  g.p_BCm = model.p_BCm();
  g.foot_radius = model.robot().foot_radius();
  g.weight_n = model.mass() * model.gravity().norm();
  return g;
}

ProbingInput MakeProbingInput(const mpc::CentroidalModel& model,
                              const estimation::EstimatedState& estimate, double t) {
  ProbingInput in;
  in.t = t;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    in.p_WF[l] = estimate.p_WF[l];
    in.f_WF[l] = estimate.f_WF[l];
    in.in_contact[l] = estimate.in_contact[l];
    in.extension_m[l] = model.leg(leg).CalcExtension(estimate.q.segment<3>(3 * leg));
  }
  const mpc::Matrix3& R = estimate.base.X_WB.linear();
  in.base_pose.head<3>() = estimate.base.X_WB.translation();
  in.base_pose[3] = std::atan2(R(1, 0), R(0, 0));
  in.base_pose[4] = std::asin(-std::clamp(R(2, 0), -1.0, 1.0));
  in.base_pose[5] = std::atan2(R(2, 1), R(2, 2));
  in.p_WCm = estimate.p_WCm;
  // A normal the machine can use: unit, pointing up (a bad fit falls back to level ground).
  const Vector3& n = estimate.surface_normal_W;
  const bool usable = n.allFinite() && n.norm() > 0.5 && n.normalized().z() > 0.5;
  in.normal_W = usable ? Vector3(n.normalized()) : Vector3::UnitZ();
  in.plane_point_W = estimate.surface_point_W.allFinite() ? estimate.surface_point_W
                                                          : Vector3::Zero();
  return in;
}

ProbingWalker::ProbingWalker(const mpc::CentroidalModel& model,
                             const config::ControllerConfig& config)
    : gait_(config.gait),
      problem_(mpc::MakeLocomotionProblem(model, config.mpc)),
      solver_(problem_, config.mpc, mpc::MakeSqpSettings(config.mpc)),
      iterations_on_replan_(
          std::max(config.mpc.sqp_iterations, config.mpc.sqp_iterations_on_replan)),
      machine_(MakeProbingSettings(config), MakeProbingGeometry(model)) {
  problem_.plan = mpc::MakeStandingPlan(model, model.MakeState(
      Vector3(0.0, 0.0, model::CalcStandingHeight(model.robot(), model::NominalStanceJoints())),
      Vector3::Zero(), model::NominalStanceJoints()), 0.0);
  solution_.plan = problem_.plan;
  solution_.policy = solver_.policy();
}

void ProbingWalker::Walk(const ProbingInput& in, const Vector2& direction_B) {
  if (machine_.walking()) {
    machine_.SetDirection(direction_B);
  } else {
    machine_.Start(in, direction_B);
  }
}

void ProbingWalker::RebuildPlan(const ProbingInput& in, const mpc::StateVector& x0) {
  mpc::Plan& plan = problem_.plan;
  const MotionPlan& m = machine_.motion();
  mpc::NodeKinematics kin;
  problem_.model.CalcKinematics(x0, mpc::InputVector::Zero(), false, &kin);
  // Stance feet are referenced where x0 has them; the friction cones and the foot constraints
  // use the estimated surface normal.
  for (std::size_t l = 0; l < kNumLegs; ++l) {
    plan.p_WF_initial[l] = kin.p_WF[l];
    plan.normal_W_initial[l] = in.normal_W;
  }
  plan.schedule.Clear();
  if (m.air_leg >= 0) {
    bool first = true;
    for (int i = 0; i < m.num_air; ++i) {
      const AirSegment& seg = m.air[static_cast<std::size_t>(i)];
      if (seg.t_end <= in.t || !(seg.t_end > seg.t_begin)) continue;  // past
      if (first) plan.p_WF_initial[static_cast<std::size_t>(m.air_leg)] = seg.p_begin;
      first = false;
      const int k = plan.schedule.num_swings();
      plan.schedule.AddSwing({m.air_leg, seg.t_begin, seg.t_end});
      mpc::TouchdownTarget& td = plan.touchdowns[static_cast<std::size_t>(k)];
      td.p_WF = seg.p_end;
      td.normal_W = in.normal_W;
      td.has_region = seg.has_region;  // the VFA's safe region on the way to the foothold
      td.region = seg.region;
      td.has_swing_shape = true;
      td.swing_shape = seg.shape;
      td.ends_on_contact = seg.ends_on_contact;
    }
  }
  plan.swing_shape = {gait_.step_height_m, gait_.liftoff_velocity_mps, gait_.touchdown_velocity_mps};
  plan.base_begin = m.base_begin;
  plan.base_end = m.base_end;
  plan.t_base_begin = m.t_base_begin;
  plan.t_base_end = m.t_base_end;
  mpc::ProbingSpec& probing = plan.probing;
  probing = mpc::ProbingSpec{};
  if (m.support_leg >= 0) {
    probing.leg = m.support_leg;
    probing.support_polygon_begin = m.sp_begin;
    probing.support_polygon_end = m.sp_end;
    probing.num_forces = m.num_forces;
    for (int i = 0; i < m.num_forces; ++i) {
      probing.forces[static_cast<std::size_t>(i)] = m.forces[static_cast<std::size_t>(i)];
    }
    probing.probing_leg_untrusted = m.probing_leg_untrusted;
  }
}

mpc::SqpStatus ProbingWalker::Step(const ProbingInput& in, const mpc::StateVector& x0,
                                   const StrideResponse* response) {
  machine_.Step(in, response);
  if (machine_.request().id != request_.id) {
    request_ = machine_.request();
    request_.t0 = in.t;
    request_.x0 = x0;
  }
  RebuildPlan(in, x0);
  // A changed motion plan (config/controller.yaml, mpc.sqp_iterations_on_replan) gets more than
  // one real-time iteration: its warm start can be far from the new optimum.
  const std::uint64_t revision = machine_.motion().revision;
  const bool replanned = revision != solved_revision_;
  solved_revision_ = revision;
  const mpc::SqpStatus status =
      replanned ? solver_.Solve(in.t, x0, iterations_on_replan_) : solver_.Solve(in.t, x0);
  solution_.status = status;
  if (mpc::IsUsable(status)) {
    solution_.plan = problem_.plan;
    solution_.policy = solver_.policy();
    solution_.t_solved = in.t;
    ++solution_.sequence;
  }
  solution_.finished = !machine_.walking();
  return status;
}

}  // namespace surefoot::probing
