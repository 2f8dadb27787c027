#include "mpc/to/grf_envelope.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace surefoot::mpc {
namespace {

static_assert(ProbingSpec::kMaxForces >= kNumEnvelopeForces, "a ProbingSpec holds the envelope");

// The first node at or after t (the contact flags of the schedule switch exactly there), or
// times.size() when there is none.
int FirstNodeAtOrAfter(const StrideTrajectory& traj, double t) {
  const auto it = std::lower_bound(traj.times.begin(), traj.times.end(), t);
  return static_cast<int>(it - traj.times.begin());
}

Vector3 FootPosition(const CentroidalModel& model, const StateVector& x, int leg) {
  NodeKinematics kin;
  model.CalcKinematics(x, InputVector::Zero(), false, &kin);
  return kin.p_WF[static_cast<std::size_t>(leg)];
}

// The first swing of `leg` in the schedule (by lift-off time), or -1.
int FirstSwing(const ModeSchedule& schedule, int leg) {
  int best = -1;
  for (int i = 0; i < schedule.num_swings(); ++i) {
    const SwingPhase& s = schedule.swing(i);
    if (s.leg == leg && (best < 0 || s.t_liftoff < schedule.swing(best).t_liftoff)) best = i;
  }
  return best;
}

// The next lift-off of `leg` after t, or +inf.
double NextLiftoff(const ModeSchedule& schedule, int leg, double t) {
  double next = std::numeric_limits<double>::infinity();
  for (int i = 0; i < schedule.num_swings(); ++i) {
    const SwingPhase& s = schedule.swing(i);
    if (s.leg == leg && s.t_liftoff >= t) next = std::min(next, s.t_liftoff);
  }
  return next;
}

[[noreturn]] void ThrowLeg(int leg, const char* why) {
  std::ostringstream msg;
  msg << "CalcGrfEnvelope: leg " << leg << " " << why;
  throw std::invalid_argument(msg.str());
}

}  // namespace

Vector3 GrfEnvelope::f_min_W() const {
  return {forces[0].f_W.x(), forces[2].f_W.y(), forces[4].f_W.z()};
}

Vector3 GrfEnvelope::f_max_W() const {
  return {forces[1].f_W.x(), forces[3].f_W.y(), forces[5].f_W.z()};
}

int CalcTouchdowns(const CentroidalModel& model, const Plan& plan,
                   const StrideTrajectory& trajectory,
                   std::array<OptimizedTouchdown, ModeSchedule::kMaxSwings>* out) {
  std::array<int, ModeSchedule::kMaxSwings> order{};
  const int num_swings = plan.schedule.num_swings();
  for (int i = 0; i < num_swings; ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.begin() + num_swings, [&plan](int a, int b) {
    return plan.schedule.swing(a).t_touchdown < plan.schedule.swing(b).t_touchdown;
  });
  int n = 0;
  for (int i = 0; i < num_swings; ++i) {
    const int sw = order[static_cast<std::size_t>(i)];
    const SwingPhase& s = plan.schedule.swing(sw);
    const int k = FirstNodeAtOrAfter(trajectory, s.t_touchdown);
    if (k >= static_cast<int>(trajectory.times.size())) continue;
    const TouchdownTarget& target = plan.touchdowns[static_cast<std::size_t>(sw)];
    OptimizedTouchdown& td = (*out)[static_cast<std::size_t>(n++)];
    td.swing = sw;
    td.leg = s.leg;
    td.t = trajectory.times[static_cast<std::size_t>(k)];
    td.p_WF = FootPosition(model, trajectory.states[static_cast<std::size_t>(k)], s.leg);
    td.p_WF_reference = target.p_WF;
    td.has_region = target.has_region;
    td.region_margin = target.has_region ? (target.region.A * td.p_WF + target.region.b).minCoeff()
                                         : std::numeric_limits<double>::infinity();
  }
  return n;
}

GrfEnvelope CalcGrfEnvelope(const CentroidalModel& model, const Plan& plan,
                            const StrideTrajectory& trajectory, int leg) {
  if (leg < 0 || leg >= kNumFeet) ThrowLeg(leg, "is not in 0..3");
  const int sw = FirstSwing(plan.schedule, leg);
  if (sw < 0) ThrowLeg(leg, "has no swing in the plan");
  const SwingPhase& s = plan.schedule.swing(sw);
  const int k_td = FirstNodeAtOrAfter(trajectory, s.t_touchdown);
  const double t_end = std::min(NextLiftoff(plan.schedule, leg, s.t_touchdown),
                                trajectory.times.empty() ? 0.0 : trajectory.times.back());
  GrfEnvelope env;
  env.leg = leg;
  env.t_touchdown = s.t_touchdown;
  env.t_end = t_end;
  bool any = false;
  for (int k = k_td; k < trajectory.num_intervals(); ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const double t = trajectory.times[ks];
    if (t >= t_end) break;
    const Vector3 f = trajectory.inputs[ks].segment<3>(idx::Force(leg));
    for (int axis = 0; axis < 3; ++axis) {
      ForceSample& lo = env.forces[static_cast<std::size_t>(2 * axis)];
      ForceSample& hi = env.forces[static_cast<std::size_t>(2 * axis + 1)];
      if (!any || f(axis) < lo.f_W(axis)) lo = {f, t};
      if (!any || f(axis) > hi.f_W(axis)) hi = {f, t};
    }
    any = true;
  }
  if (!any) ThrowLeg(leg, "does not stand for an interval after its swing inside the trajectory");
  env.p_WF = FootPosition(model, trajectory.states[static_cast<std::size_t>(k_td)], leg);
  return env;
}

StrideResult CalcStrideResult(const CentroidalModel& model, const Plan& plan,
                              const StrideTrajectory& trajectory) {
  if (plan.schedule.num_swings() == 0) {
    throw std::invalid_argument("CalcStrideResult: the plan has no swing, so no probing leg");
  }
  int leg = plan.probing.leg;
  if (leg < 0) {
    int first = 0;
    for (int i = 1; i < plan.schedule.num_swings(); ++i) {
      if (plan.schedule.swing(i).t_liftoff < plan.schedule.swing(first).t_liftoff) first = i;
    }
    leg = plan.schedule.swing(first).leg;
  }
  StrideResult result;
  result.envelope = CalcGrfEnvelope(model, plan, trajectory, leg);
  result.num_touchdowns = CalcTouchdowns(model, plan, trajectory, &result.touchdowns);
  return result;
}

void ProbingSequence::ApplyTo(ProbingSpec* spec) const {
  spec->leg = leg;
  for (std::size_t i = 0; i < segments.size(); ++i) spec->forces[i] = segments[i];
  spec->num_forces = kNumEnvelopeForces;
}

ProbingSequence MakeProbingSequence(const GrfEnvelope& envelope, double t_begin,
                                    const config::ProbingConfig& probing) {
  const double hold = probing.envelope_hold_s;
  if (!std::isfinite(hold) || !(hold > 0.0)) {
    std::ostringstream msg;
    msg << "ProbingConfig.envelope_hold_s = " << hold << " is out of range (allowed: > 0, finite)";
    throw std::invalid_argument(msg.str());
  }
  if (!std::isfinite(t_begin)) throw std::invalid_argument("MakeProbingSequence: t_begin is not finite");
  // A stable insertion sort by the normal force: std::stable_sort may allocate a buffer, and this
  // runs on the mpc thread (the probing state machine).
  std::array<int, kNumEnvelopeForces> order{0, 1, 2, 3, 4, 5};
  const auto fz = [&envelope](int i) { return envelope.forces[static_cast<std::size_t>(i)].f_W.z(); };
  for (std::size_t i = 1; i < order.size(); ++i) {
    for (std::size_t j = i; j > 0 && fz(order[j]) < fz(order[j - 1]); --j) std::swap(order[j], order[j - 1]);
  }
  ProbingSequence seq;
  seq.leg = envelope.leg;
  for (std::size_t i = 0; i < order.size(); ++i) {
    ProbingForceSegment& seg = seq.segments[i];
    seg.t_begin = t_begin + static_cast<double>(i) * hold;
    seg.t_end = seg.t_begin + hold;
    seg.f_W = envelope.forces[static_cast<std::size_t>(order[i])].f_W;
  }
  return seq;
}

}  // namespace surefoot::mpc
