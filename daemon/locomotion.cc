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
  out->surface_normal_W = ToVector(snapshot.surface_normal_W);
  out->surface_point_W = ToVector(snapshot.surface_point_W);
}

Locomotion::Locomotion(const model::RobotModel& model, const config::RobotConfig& robot,
                       const config::ControllerConfig& controller)
    : centroidal_(model, ToVector(robot.nominal_stance)),
      walker_(centroidal_, controller.mpc, controller.gait),
      prober_(centroidal_, controller),
      // Three slots of the walkers' size, so that copying a solution in allocates nothing (both
      // walkers' solutions have the same horizon, hence the same sizes).
      solutions_(WalkSolution{walker_.solution(), 0}) {}

void Locomotion::Step(const DaemonState& state) {
  if (state.mode != ControlMode::kWalking || !state.estimate.valid) {
    stop_sent_ = false;
    return_safe_sent_ = false;
    if (probing_ && prober_.walking()) prober_.Abort(Seconds(state.time));  // the rt loop ended it
    probing_ = false;
    return;
  }
  EstimateOf(state, &estimate_);
  const mpc::StateVector x0 = wbc::CalcCentroidalState(centroidal_, estimate_);
  const double t = Seconds(state.time);
  if (state.walk.probe) {
    StepProbing(state, x0, t);
    return;
  }
  probing_ = false;
  if (state.walk.request != seen_request_) {
    seen_request_ = state.walk.request;
    stop_sent_ = false;
    const auto& d = state.walk.direction_B;
    walker_.Walk(t, x0, Eigen::Vector2d(d[0], d[1]), state.walk.speed);
  }
  if (state.walk.stopping && !stop_sent_) {
    stop_sent_ = true;
    walker_.Stop();
  }
  const mpc::SqpStatus status = walker_.Step(t, x0);
  CountSolve(status);
  HandOff(state, walker_.solution(), status);
}

void Locomotion::CountSolve(mpc::SqpStatus status) {
  solves_.fetch_add(1, std::memory_order_relaxed);
  if (!mpc::IsUsable(status)) failures_.fetch_add(1, std::memory_order_relaxed);
}

void Locomotion::HandOff(const DaemonState& state, const mpc::MpcSolution& solution,
                         mpc::SqpStatus status) {
  WalkSolution& slot = solutions_.back();
  slot.walk = state.walk.walk;
  slot.solution = solution;
  slot.solution.status = status;
  slot.solution.sequence = ++sequence_;
  fresh_ = true;
}

void Locomotion::StepProbing(const DaemonState& state, const mpc::StateVector& x0, double t) {
  const probing::ProbingInput input = probing::MakeProbingInput(centroidal_, estimate_, t);
  if (state.walk.walk != seen_walk_ || !probing_) {
    // A new walk starts the machine afresh, even if the last one had not ended by itself.
    if (prober_.walking()) prober_.Abort(t);
    seen_walk_ = state.walk.walk;
    seen_request_ = 0;
    stop_sent_ = false;
    return_safe_sent_ = false;
    probing_ = true;
  }
  if (state.walk.request != seen_request_) {
    seen_request_ = state.walk.request;
    const auto& d = state.walk.direction_B;
    prober_.Walk(input, Eigen::Vector2d(d[0], d[1]));
  }
  if (state.walk.stopping && !stop_sent_) {
    stop_sent_ = true;
    prober_.Stop(false);
  }
  if (state.walk.return_safe && !return_safe_sent_) {
    return_safe_sent_ = true;
    prober_.Stop(true);
  }
  planning_.responses.Fetch();
  const probing::StrideResponse& latest = planning_.responses.latest();
  const mpc::SqpStatus status = prober_.Step(input, x0, latest.id != 0 ? &latest : nullptr);
  CountSolve(status);
  if (prober_.request().id != 0 && prober_.request().id != sent_stride_request_) {
    sent_stride_request_ = prober_.request().id;
    planning_.requests.back() = prober_.request();
    planning_.requests.Publish();
  }
  const probing::ProbingMachine& machine = prober_.machine();
  for (int i = 0; i < machine.num_reports(); ++i) {
    ProbingRecord record;
    record.is_report = true;
    record.report = machine.report(i);
    if (!records_.Push(record)) records_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  for (int i = 0; i < machine.num_events(); ++i) {
    ProbingRecord record;
    record.is_report = false;
    record.event = machine.event(i);
    if (!records_.Push(record)) records_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  pending_status_ = machine.status();
  HandOff(state, prober_.solution(), status);
}

void Locomotion::Publish() {
  if (!fresh_) return;
  fresh_ = false;
  solutions_.Publish();
  status_.back() = pending_status_;
  status_.Publish();
}

const mpc::MpcSolution* Locomotion::FetchSolution() noexcept {
  solutions_.Fetch();
  // Step numbers its solutions from 1: the initial value (0) was never solved.
  return solutions_.latest().solution.sequence == 0 ? nullptr : &solutions_.latest().solution;
}

const probing::ProbingStatus& Locomotion::FetchProbingStatus() noexcept {
  status_.Fetch();
  return status_.latest();
}

StridePlannerComponent::StridePlannerComponent(StridePlanning& planning,
                                               const mpc::CentroidalModel& model,
                                               const config::ControllerConfig& controller)
    : planning_(planning), planner_(model, controller.mpc, controller.gait) {}

bool StridePlannerComponent::RunPending() {
  planning_.requests.Fetch();
  const probing::StrideRequest& request = planning_.requests.latest();
  if (request.id == 0 || request.id == solved_) return false;
  solved_ = request.id;
  planner_.Solve(request, &planning_.responses.back());
  last_job_s_ = planning_.responses.back().solve_time_s;
  last_job_cpu_s_ = planning_.responses.back().solve_cpu_s;
  last_job_iterations_ = planning_.responses.back().iterations;
  jobs_.fetch_add(1, std::memory_order_relaxed);
  fresh_ = true;
  return true;
}

void StridePlannerComponent::Publish() {
  if (!fresh_) return;
  fresh_ = false;
  planning_.responses.Publish();
}

}  // namespace surefoot::daemon
