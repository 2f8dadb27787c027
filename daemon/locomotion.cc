#include "daemon/locomotion.h"

#include <chrono>

#include "wbc/policy_reference.h"

namespace surefoot::daemon {
namespace {

model::Vector12 ToVector(const std::array<double, hal::kNumJoints>& joints) {
  model::Vector12 q;
  for (int j = 0; j < hal::kNumJoints; ++j) q[j] = joints[static_cast<std::size_t>(j)];
  return q;
}

model::Vector3 ToVector(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

double Seconds(std::chrono::nanoseconds t) { return std::chrono::duration<double>(t).count(); }

}  // namespace

void EstimateOf(const DaemonState& state, estimation::EstimatedState* out) {
  const EstimateSnapshot& snapshot = state.estimate;
  out->stamp = state.time;
  out->valid = snapshot.valid;
  const auto& q = snapshot.quaternion_WB;
  const model::Matrix3 R_WB = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  out->base.X_WB = model::Isometry3::Identity();
  out->base.X_WB.linear() = R_WB;
  out->base.X_WB.translation() = ToVector(snapshot.p_WB);
  out->base.v_WB = ToVector(snapshot.v_WB);
  out->base.w_WB = ToVector(snapshot.w_WB);
  out->base.w_B = R_WB.transpose() * out->base.w_WB;
  for (int j = 0; j < hal::kNumJoints; ++j) {
    const hal::JointState& joint = state.measured.joints[static_cast<std::size_t>(j)];
    out->q[j] = joint.position;
    out->qd[j] = joint.velocity;
    out->tau[j] = joint.torque;
  }
  out->base.v.head<3>() = R_WB.transpose() * out->base.v_WB;
  out->base.v.segment<3>(3) = out->base.w_B;
  out->base.v.tail<12>() = out->qd;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto i = static_cast<std::size_t>(leg);
    out->p_WF[i] = ToVector(snapshot.p_WF[i]);
    out->base.p_WF[i] = out->p_WF[i];
    out->f_WF[i] = ToVector(snapshot.f_WF[i]);
    out->in_contact[i] = snapshot.in_contact[i];
  }
  out->p_WCm = ToVector(snapshot.p_WCm);
}

Locomotion::Locomotion(const model::RobotModel& model, const config::RobotConfig& robot,
                       const config::ControllerConfig& controller)
    : centroidal_(model, ToVector(robot.nominal_stance)),
      walker_(centroidal_, controller.mpc, controller.gait),
      // Three slots of the walker's size, so that copying a solution in allocates nothing.
      solutions_(WalkSolution{walker_.solution(), 0}) {}

void Locomotion::Step(const DaemonState& state) {
  if (state.mode != ControlMode::kWalking || !state.estimate.valid) {
    stop_sent_ = false;
    return;
  }
  EstimateOf(state, &estimate_);
  const mpc::StateVector x0 = wbc::CalcCentroidalState(centroidal_, estimate_);
  const double t = Seconds(state.time);
  if (state.walk.request != seen_request_) {
    seen_request_ = state.walk.request;
    stop_sent_ = false;
    const auto& d = state.walk.direction_B;
    walker_.Walk(t, x0, Eigen::Vector2d(d[0], d[1]));
  }
  if (state.walk.stopping && !stop_sent_) {
    stop_sent_ = true;
    walker_.Stop();
  }
  const mpc::SqpStatus status = walker_.Step(t, x0);
  solves_.fetch_add(1, std::memory_order_relaxed);
  if (!mpc::IsUsable(status)) failures_.fetch_add(1, std::memory_order_relaxed);
  WalkSolution& slot = solutions_.back();
  slot.walk = state.walk.walk;
  mpc::MpcSolution& out = slot.solution;
  out = walker_.solution();
  out.status = status;
  out.sequence = ++sequence_;
  fresh_ = true;
}

void Locomotion::Publish() {
  if (!fresh_) return;
  fresh_ = false;
  solutions_.Publish();
}

const mpc::MpcSolution* Locomotion::FetchSolution() noexcept {
  solutions_.Fetch();
  // Step numbers its solutions from 1: the initial value (0) was never solved.
  return solutions_.latest().solution.sequence == 0 ? nullptr : &solutions_.latest().solution;
}

}  // namespace surefoot::daemon
