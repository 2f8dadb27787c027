#include "mpc/ocp/plan.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "model/algorithms.h"

namespace surefoot::mpc {
namespace {

Vector6 PoseOf(const StateVector& x) {
  Vector6 pose;
  pose << x.segment<3>(idx::kBasePosition), x.segment<3>(idx::kBaseEuler);
  return pose;
}

}  // namespace

Vector3 Plan::FindFoothold(int leg, double t) const {
  const int last = schedule.FindLastTouchdown(leg, t);
  return last >= 0 ? touchdowns[static_cast<std::size_t>(last)].p_WF
                   : p_WF_initial[static_cast<std::size_t>(leg)];
}

Vector3 Plan::FindSwingStart(int sw) const {
  const SwingPhase& s = schedule.swing(sw);
  return FindFoothold(s.leg, s.t_liftoff);
}

void Plan::Sample(const CentroidalModel& model, double t, NodeParams* params) const {
  NodeParams& p = *params;
  p.t = t;
  p.contact = schedule.ContactsAt(t);
  // Base: linear interpolation, clamped outside [t_base_begin, t_base_end].
  const double duration = t_base_end - t_base_begin;
  Vector6 pose = base_end;
  Vector6 pose_rate = Vector6::Zero();
  if (duration > 0.0) {
    const double s = std::clamp((t - t_base_begin) / duration, 0.0, 1.0);
    pose = base_begin + s * (base_end - base_begin);
    if (t >= t_base_begin && t < t_base_end) pose_rate = (base_end - base_begin) / duration;
  }
  const Vector3 p_WB = pose.head<3>();
  const Vector3 e = pose.tail<3>();
  const Matrix3 R = CalcRotationFromZyx(e);
  const Vector3 v_WB = pose_rate.head<3>();
  const Vector3 w_WB = CalcZyxRateToAngularVelocity(e) * pose_rate.tail<3>();

  int num_stance = 0;
  for (int leg = 0; leg < kNumFeet; ++leg) num_stance += p.contact[static_cast<std::size_t>(leg)] ? 1 : 0;
  const double weight_share = num_stance > 0 ? -model.mass() * model.gravity().z() / num_stance : 0.0;

  p.x_ref.setZero();
  p.x_ref.segment<3>(idx::kBasePosition) = p_WB;
  p.x_ref.segment<3>(idx::kBaseEuler) = e;
  p.u_ref.setZero();
  for (int leg = 0; leg < kNumFeet; ++leg) {
    const auto l = static_cast<std::size_t>(leg);
    const int sw = schedule.FindSwing(leg, t);
    p.has_region[l] = false;
    if (sw >= 0) {
      const SwingPhase& s = schedule.swing(sw);
      const TouchdownTarget& td = touchdowns[static_cast<std::size_t>(sw)];
      CalcSwingReference(FindSwingStart(sw), td.p_WF, s.t_liftoff, s.t_touchdown, SwingShapeOf(sw), t,
                         &p.p_WF_ref[l], &p.v_WF_ref[l]);
      p.normal_W[l] = td.normal_W;
    } else {
      const int last = schedule.FindLastTouchdown(leg, t);
      p.v_WF_ref[l].setZero();
      if (last >= 0) {
        const TouchdownTarget& td = touchdowns[static_cast<std::size_t>(last)];
        p.p_WF_ref[l] = td.p_WF;
        p.normal_W[l] = td.normal_W;
        p.has_region[l] = td.has_region;
        p.region[l] = td.region;
      } else {
        p.p_WF_ref[l] = p_WF_initial[l];
        p.normal_W[l] = normal_W_initial[l];
      }
      p.u_ref.segment<3>(idx::Force(leg)) = Vector3(0.0, 0.0, weight_share);
    }
    // Joints by IK of the foot reference relative to the base reference; where the target is out
    // of reach the IK's closest pose is used (a reference, not a command).
    const Vector3 p_BF = R.transpose() * (p.p_WF_ref[l] - p_WB);
    Vector3 q_leg = Vector3::Zero();
    model::SolveLegInverseKinematics(model.robot(), leg, p_BF, &q_leg);
    Vector3 p_check;
    Matrix3 J;
    model.leg(leg).Calc(q_leg, &p_check, &J);
    const Vector3 v_BF = R.transpose() * (p.v_WF_ref[l] - v_WB - w_WB.cross(p.p_WF_ref[l] - p_WB));
    const Eigen::PartialPivLU<Matrix3> lu(J);
    const Vector3 qd_leg = std::abs(J.determinant()) > 1e-6 ? Vector3(lu.solve(v_BF)) : Vector3::Zero();
    p.x_ref.segment<3>(idx::LegJoints(leg)) = q_leg;
    p.u_ref.segment<3>(idx::LegJointVelocities(leg)) = qd_leg;
  }

  // Probing constraints.
  p.support_polygon_excluded_leg = -1;
  p.probing_force_leg = -1;
  p.f_probe_W.setZero();
  if (probing.leg >= 0 && probing.leg < kNumFeet) {
    if (t >= probing.support_polygon_begin && t < probing.support_polygon_end) {
      p.support_polygon_excluded_leg = probing.leg;
    }
    if (p.contact[static_cast<std::size_t>(probing.leg)]) {
      for (int i = 0; i < probing.num_forces; ++i) {
        const ProbingForceSegment& seg = probing.forces[static_cast<std::size_t>(i)];
        if (t >= seg.t_begin && t < seg.t_end) {
          p.probing_force_leg = probing.leg;
          p.f_probe_W = seg.f_W;
        }
      }
    }
  }
}

Plan MakeCrawlPlan(const CentroidalModel& model, const StateVector& x0, double t0,
                   const config::GaitConfig& gait, const CrawlRequest& request) {
  Plan plan;
  plan.schedule = MakeCrawlSchedule(t0, gait.stride_duration_s, request.swing_fraction,
                                    request.first_leg, request.num_swings);
  NodeKinematics kin;
  model.CalcKinematics(x0, InputVector::Zero(), false, &kin);
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    plan.p_WF_initial[l] = kin.p_WF[l];
    plan.normal_W_initial[l] = Vector3::UnitZ();
  }
  plan.base_begin = PoseOf(x0);
  plan.base_end = plan.base_begin;
  const double yaw = x0(idx::kBaseEuler);
  plan.base_end.head<3>() += Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * request.base_displacement_B;
  plan.t_base_begin = t0;
  const double slots = std::max(1, request.num_swings);
  plan.t_base_end = t0 + gait.stride_duration_s * slots / 4.0;
  plan.swing_shape = {gait.step_height_m, gait.liftoff_velocity_mps, gait.touchdown_velocity_mps};
  const Matrix3 R_end = CalcRotationFromZyx(plan.base_end.tail<3>());
  const model::Vector12 q_nominal = model::NominalStanceJoints();
  for (int j = 0; j < plan.schedule.num_swings(); ++j) {
    const auto js = static_cast<std::size_t>(j);
    if (request.use_given_touchdowns) {
      plan.touchdowns[js] = request.touchdowns[js];
      continue;
    }
    const int leg = plan.schedule.swing(j).leg;
    Vector3 p_BF;
    Matrix3 J;
    model.leg(leg).Calc(q_nominal.segment<3>(3 * leg), &p_BF, &J);
    TouchdownTarget& td = plan.touchdowns[js];
    td.p_WF = plan.base_end.head<3>() + R_end * p_BF;
    td.p_WF.z() = plan.p_WF_initial[static_cast<std::size_t>(leg)].z();
    td.normal_W = Vector3::UnitZ();
    td.has_region = false;
  }
  return plan;
}

Plan MakeStandingPlan(const CentroidalModel& model, const StateVector& x0, double t0) {
  config::GaitConfig gait;
  CrawlRequest request;
  request.num_swings = 0;
  Plan plan = MakeCrawlPlan(model, x0, t0, gait, request);
  return plan;
}

}  // namespace surefoot::mpc
