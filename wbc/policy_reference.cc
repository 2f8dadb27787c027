#include "wbc/policy_reference.h"

#include <algorithm>
#include <cmath>

#include "model/algorithms.h"
#include "mpc/ocp/swing_trajectory.h"

namespace surefoot::wbc {

mpc::StateVector CalcCentroidalState(const mpc::CentroidalModel& model,
                                     const estimation::EstimatedState& state) {
  model::RobotData data(model.robot());
  const model::Configuration config{state.base.X_WB, state.q};
  const model::Matrix6x18& A_G = model::CalcCentroidalMomentumMatrix(model.robot(), config, &data);
  const model::Vector6 h = A_G * state.base.v;
  const model::Matrix3& R = state.base.X_WB.linear();
  mpc::StateVector x = mpc::StateVector::Zero();
  x.segment<3>(mpc::idx::kLinearMomentum) = h.head<3>() / model.mass();
  x.segment<3>(mpc::idx::kAngularMomentum) = h.tail<3>() / model.mass();
  x.segment<3>(mpc::idx::kBasePosition) = state.base.X_WB.translation();
  x(mpc::idx::kBaseEuler) = std::atan2(R(1, 0), R(0, 0));
  x(mpc::idx::kBaseEuler + 1) = std::asin(-std::clamp(R(2, 0), -1.0, 1.0));
  x(mpc::idx::kBaseEuler + 2) = std::atan2(R(2, 1), R(2, 2));
  x.segment<12>(mpc::idx::kJoints) = state.q;
  return x;
}

void MakeTrackingReference(const mpc::CentroidalModel& model, const mpc::MpcSolution& solution,
                           double t, WbcReference* out) {
  MakeTrackingReference(model, solution, t, TrackingReferenceSettings{}, nullptr, out);
}

void MakeTrackingReference(const mpc::CentroidalModel& model, const mpc::MpcSolution& solution,
                           double t, const TrackingReferenceSettings& settings,
                           const estimation::EstimatedState* estimate, WbcReference* out) {
  const mpc::Plan& plan = solution.plan;
  const mpc::StateVector x = solution.policy.CalcState(t);
  const mpc::InputVector u = solution.policy.CalcInput(t);
  mpc::NodeKinematics kin;
  model.CalcKinematics(x, u, false, &kin);

  WbcReference& r = *out;
  r = WbcReference{};
  r.p_WB = x.segment<3>(mpc::idx::kBasePosition);
  r.R_WB = kin.R_WB;
  r.v_WB = kin.p_dot;
  r.w_WB = kin.w_WB;

  const mpc::ContactFlags contact = plan.schedule.ContactsAt(t);
  mpc::Vector3 f_sum = mpc::Vector3::Zero();
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    r.stance[l] = contact[l];
    if (contact[l]) {
      r.f_WF[l] = u.segment<3>(mpc::idx::Force(leg));
      f_sum += r.f_WF[l];
      r.p_WF[l] = plan.FindFoothold(leg, t);
      continue;
    }
    const int sw = plan.schedule.FindSwing(leg, t);
    const mpc::SwingPhase& phase = plan.schedule.swing(sw);
    const mpc::TouchdownTarget& target = plan.touchdowns[static_cast<std::size_t>(sw)];
    if (settings.swing_from_plan) {
      mpc::CalcSwingReference(plan.FindSwingStart(sw), target.p_WF, phase.t_liftoff,
                              phase.t_touchdown, plan.SwingShapeOf(sw), t, &r.p_WF[l], &r.v_WF[l]);
    } else {
      r.p_WF[l] = kin.p_WF[l];
      r.v_WF[l] = kin.v_WF[l];
    }
    if (estimate != nullptr && estimate->in_contact[l]) {
      const double progress = (t - phase.t_liftoff) / (phase.t_touchdown - phase.t_liftoff);
      if (target.ends_on_contact || progress >= 1.0 - settings.early_contact_window) {
        r.stance[l] = true;  // an early touch-down: the QP loads the foot from now on
        r.f_WF[l].setZero();
        r.v_WF[l].setZero();
      }
    }
  }
  // Feed-forward of the centroidal model: CoM acceleration and the angular momentum's rate
  // (the rotation of the inertia neglected).
  r.a_WB = f_sum / model.mass() + model.gravity();
  const mpc::StateVector dx = model.CalcFlowMap(u, kin);
  r.dw_WB = kin.M * dx.segment<3>(mpc::idx::kAngularMomentum);

  // The probing foot (paper Sec. II-C): its MPC force tracked while it presses an envelope force,
  // and not a support of the state estimator while it may give way.
  const int probing = plan.probing.leg;
  if (probing >= 0 && probing < model::kNumLegs && r.stance[static_cast<std::size_t>(probing)]) {
    const auto l = static_cast<std::size_t>(probing);
    for (int i = 0; i < plan.probing.num_forces; ++i) {
      const mpc::ProbingForceSegment& seg = plan.probing.forces[static_cast<std::size_t>(i)];
      if (t >= seg.t_begin && t < seg.t_end) r.force_tracking_weight[l] = settings.probing_force_weight;
    }
    r.untrusted_stance[l] = plan.probing.probing_leg_untrusted &&
                            t >= plan.probing.support_polygon_begin &&
                            t < plan.probing.support_polygon_end;
  }

  // Unload a leg before its scheduled lift-off.
  if (settings.unload_duration_s > 0.0) {
    for (int i = 0; i < plan.schedule.num_swings(); ++i) {
      const mpc::SwingPhase& s = plan.schedule.swing(i);
      const double lead = s.t_liftoff - t;
      if (lead > 0.0 && lead < settings.unload_duration_s) {
        const auto l = static_cast<std::size_t>(s.leg);
        r.max_normal_force_n[l] = settings.unload_cap_n * lead / settings.unload_duration_s;
      }
    }
  }
}

}  // namespace surefoot::wbc
