#include "mpc/walk/crawl_walker.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "model/algorithms.h"
#include "model/support_polygon.h"
#include "mpc/ocp/mode_schedule.h"

namespace surefoot::mpc {
namespace {

// Throws for `value` outside [lo, hi] (or (lo, hi] when `lo_open`), naming `field`.
void CheckRange(const std::string& field, double value, double lo, double hi, bool lo_open) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (ok) return;
  std::ostringstream msg;
  msg << field << " = " << value << " is out of range (allowed: " << (lo_open ? "(" : "[") << lo
      << ", " << hi << "])";
  throw std::invalid_argument(msg.str());
}

void Validate(const config::GaitConfig& g, const CrawlWalkerSettings& s) {
  CheckRange("GaitConfig.stride_duration_s", g.stride_duration_s, 0.0, 60.0, true);
  CheckRange("GaitConfig.target_distance_m", g.target_distance_m, 0.0, 0.5, false);
  CheckRange("GaitConfig.step_height_m", g.step_height_m, 0.0, 0.3, true);
  CheckRange("GaitConfig.liftoff_velocity_mps", g.liftoff_velocity_mps, 0.0, 2.0, false);
  CheckRange("GaitConfig.touchdown_velocity_mps", g.touchdown_velocity_mps, -2.0, 0.0, false);
  CheckRange("GaitConfig.nominal_height_m", g.nominal_height_m, 0.1, 1.0, false);
  if (!(std::isfinite(s.swing_fraction) && s.swing_fraction > 0.0 && s.swing_fraction < 1.0)) {
    std::ostringstream msg;
    msg << "CrawlWalkerSettings.swing_fraction = " << s.swing_fraction
        << " is out of range (allowed: (0, 1))";
    throw std::invalid_argument(msg.str());
  }
  CheckRange("CrawlWalkerSettings.com_margin_m", s.com_margin_m, 0.0, 0.2, false);
  CheckRange("CrawlWalkerSettings.first_leg", s.first_leg, 0.0, 3.0, false);
  CheckRange("CrawlWalkerSettings.stop_shift_s", s.stop_shift_s, 0.0, 10.0, true);
  CheckRange("CrawlWalkerSettings.stop_tolerance_m", s.stop_tolerance_m, 0.0, 0.2, true);
  CheckRange("CrawlWalkerSettings.support_polygon_lead_s", s.support_polygon_lead_s, 0.0, 10.0,
             false);
}

Eigen::Matrix2d YawRotation2(double yaw) {
  Eigen::Matrix2d R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

}  // namespace

CrawlWalker::CrawlWalker(const CentroidalModel& model, const config::MpcConfig& mpc,
                         const config::GaitConfig& gait, const CrawlWalkerSettings& settings)
    : gait_(gait),
      settings_(settings),
      problem_(MakeLocomotionProblem(model, mpc)),
      solver_(problem_, mpc, MakeSqpSettings(mpc)),
      horizon_s_(mpc.horizon_s) {
  Validate(gait_, settings_);
  step_m_ = gait_.target_distance_m;
  const model::Vector12 q = model::NominalStanceJoints();
  for (int leg = 0; leg < kNumFeet; ++leg) {
    Matrix3 J;
    model.leg(leg).Calc(q.segment<3>(3 * leg), &p_BF_nominal_[static_cast<std::size_t>(leg)], &J);
  }
  solution_.policy = solver_.policy();
  // Until the first Stand: standing at the nominal pose over the origin.
  const StateVector x = model.MakeState(
      Vector3(0.0, 0.0, model::CalcStandingHeight(model.robot(), q)), Vector3::Zero(), q);
  Reset(0.0, x, false);
  RebuildPlan(0.0, x);
  solution_.plan = problem_.plan;
}

void CrawlWalker::Reset(double t, const StateVector& x0, bool walk) {
  NodeKinematics kin;
  problem_.model.CalcKinematics(x0, InputVector::Zero(), false, &kin);
  double ground = 0.0;
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    stance_feet_[l] = kin.p_WF[l];
    ground += 0.25 * kin.p_WF[l].z();
  }
  planned_feet_ = stance_feet_;
  ground -= problem_.model.robot().foot_radius();
  height_ = ground + gait_.nominal_height_m;
  yaw_ = x0(idx::kBaseEuler);
  Vector6 pose;
  pose << x0(idx::kBasePosition), x0(idx::kBasePosition + 1), height_, yaw_, 0.0, 0.0;
  num_swings_ = 0;
  num_waypoints_ = 0;
  AddWaypoint(t, pose);
  planned_end_ = t;
  walking_ = walk;
  stop_requested_ = false;
  stopping_ = false;
}

void CrawlWalker::Stand(double t, const StateVector& x0) { Reset(t, x0, false); }

void CrawlWalker::Walk(double t, const StateVector& x0, const Eigen::Vector2d& direction_B,
                       double speed_mps) {
  if (!direction_B.allFinite()) return;
  const double norm = direction_B.norm();
  direction_B_ = norm > 1e-9 ? Eigen::Vector2d(direction_B / norm) : Eigen::Vector2d::Zero();
  if (speed_mps > 0.0) {  // NaN and non-positive speeds fail this
    step_m_ = std::min(gait_.target_distance_m, speed_mps * gait_.stride_duration_s);
  }
  // A walk whose plan has run out (a stop that finished, or Steps that ceased) starts afresh.
  if (walking_ && t >= planned_end_) walking_ = false;
  if (walking_ && stop_requested_) {
    stop_requested_ = false;  // the stop had not begun: walk on
    return;
  }
  if (walking_ && stopping_) {
    // Resume after the swing the stop let finish: drop the move to the standing pose.
    stopping_ = false;
    while (num_waypoints_ > 1 && waypoints_[static_cast<std::size_t>(num_waypoints_ - 1)].t > planned_end_) {
      --num_waypoints_;
    }
    return;
  }
  if (walking_) return;  // the new direction applies from the next stride
  Reset(t, x0, true);
}

void CrawlWalker::Stop() {
  if (walking_ && !stopping_) stop_requested_ = true;
}

void CrawlWalker::AddWaypoint(double t, const Vector6& pose) {
  if (num_waypoints_ >= kMaxWaypoints) return;  // cannot happen with two strides planned
  waypoints_[static_cast<std::size_t>(num_waypoints_++)] = {t, pose};
}

Vector6 CrawlWalker::StandingPose(const std::array<Vector3, kNumFeet>& feet) const {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d nominal = Eigen::Vector2d::Zero();
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    centre += 0.25 * feet[l].head<2>();
    nominal += 0.25 * p_BF_nominal_[l].head<2>();
  }
  const Eigen::Vector2d xy = centre - YawRotation2(yaw_) * nominal;
  Vector6 pose;
  pose << xy.x(), xy.y(), height_, yaw_, 0.0, 0.0;
  return pose;
}

bool CrawlWalker::PlanStride() {
  if (num_swings_ + 4 > kMaxSwings || num_waypoints_ + 8 > kMaxWaypoints) return false;
  const Vector6 start = StandingPose(planned_feet_);
  Vector6 target = start;
  const Eigen::Matrix2d R2 = YawRotation2(yaw_);
  target.head<2>() += step_m_ * (R2 * direction_B_);
  const Matrix3 R = CalcRotationFromZyx(target.segment<3>(3));
  const std::array<int, 4> order = CrawlLegOrder(settings_.first_leg);
  const double slot = gait_.stride_duration_s / 4.0;
  const double sf = settings_.swing_fraction;
  const Eigen::Vector2d p_BCm = R2 * problem_.model.p_BCm().head<2>();
  std::array<Vector3, kNumFeet> feet = planned_feet_;
  const double t_stride = planned_end_;
  for (int j = 0; j < 4; ++j) {
    const int leg = order[static_cast<std::size_t>(j)];
    const auto l = static_cast<std::size_t>(leg);
    const double t_slot = t_stride + j * slot;
    const double t_liftoff = t_slot + (1.0 - sf) * slot;
    const double t_touchdown = t_slot + slot;
    // Progress along the stride at the swing's middle, then the CoM into the other three feet.
    const double s = (j + 1.0 - 0.5 * sf) / 4.0;
    Vector6 pose = start + s * (target - start);
    model::Triangle2 tri;
    std::size_t corner = 0;
    for (std::size_t other = 0; other < kNumFeet; ++other) {
      if (other != l) tri[corner++] = feet[other].head<2>();
    }
    const Eigen::Vector2d com = pose.head<2>() + p_BCm;
    // The smallest base shift that gives the margin.
    pose.head<2>() += model::CalcNearestPointWithMargin(tri, com, settings_.com_margin_m) - com;
    AddWaypoint(t_liftoff, pose);
    AddWaypoint(t_touchdown, pose);
    PlannedSwing& sw = swings_[static_cast<std::size_t>(num_swings_++)];
    sw.leg = leg;
    sw.t_liftoff = t_liftoff;
    sw.t_touchdown = t_touchdown;
    sw.p_touchdown = target.head<3>() + R * p_BF_nominal_[l];
    sw.p_touchdown.z() = feet[l].z();
    feet[l] = sw.p_touchdown;
  }
  planned_feet_ = feet;
  planned_end_ = t_stride + gait_.stride_duration_s;
  return true;
}

void CrawlWalker::DropPast(double t) {
  int done = 0;
  while (done < num_swings_ && swings_[static_cast<std::size_t>(done)].t_touchdown <= t) ++done;
  if (done > 0) {
    std::copy(swings_.begin() + done, swings_.begin() + num_swings_, swings_.begin());
    num_swings_ -= done;
  }
  // Keep the last waypoint at or before t and everything after it.
  int first = 0;
  while (first + 1 < num_waypoints_ && waypoints_[static_cast<std::size_t>(first + 1)].t <= t) ++first;
  if (first > 0) {
    std::copy(waypoints_.begin() + first, waypoints_.begin() + num_waypoints_, waypoints_.begin());
    num_waypoints_ -= first;
  }
}

void CrawlWalker::ApplyStop(double t) {
  stop_requested_ = false;
  // Keep only the swing in progress.
  int keep = 0;
  while (keep < num_swings_ && swings_[static_cast<std::size_t>(keep)].t_liftoff <= t) ++keep;
  num_swings_ = keep;
  double t_end = t;
  std::array<Vector3, kNumFeet> feet = stance_feet_;
  for (int i = 0; i < keep; ++i) {
    const PlannedSwing& sw = swings_[static_cast<std::size_t>(i)];
    t_end = std::max(t_end, sw.t_touchdown);
    feet[static_cast<std::size_t>(sw.leg)] = sw.p_touchdown;
  }
  // The base pose at t_end on the current waypoints, then the move over the feet.
  Vector6 pose_end = waypoints_[static_cast<std::size_t>(num_waypoints_ - 1)].pose;
  for (int i = 1; i < num_waypoints_; ++i) {
    const Waypoint& a = waypoints_[static_cast<std::size_t>(i - 1)];
    const Waypoint& b = waypoints_[static_cast<std::size_t>(i)];
    if (b.t >= t_end) {
      const double s = b.t > a.t ? std::clamp((t_end - a.t) / (b.t - a.t), 0.0, 1.0) : 1.0;
      pose_end = a.pose + s * (b.pose - a.pose);
      break;
    }
  }
  while (num_waypoints_ > 1 && waypoints_[static_cast<std::size_t>(num_waypoints_ - 1)].t >= t_end) {
    --num_waypoints_;
  }
  AddWaypoint(t_end, pose_end);
  const Vector6 standing = StandingPose(feet);
  AddWaypoint(t_end + settings_.stop_shift_s, standing);
  t_stand_ = t_end + settings_.stop_shift_s;
  stand_xy_ = standing.head<2>();
  planned_feet_ = feet;
  planned_end_ = t_end;
  stopping_ = true;
}

void CrawlWalker::RebuildPlan(double t, const StateVector& x0) {
  Plan& plan = problem_.plan;
  NodeKinematics kin;
  problem_.model.CalcKinematics(x0, InputVector::Zero(), false, &kin);
  std::array<bool, kNumFeet> swinging{};
  for (int i = 0; i < num_swings_; ++i) {
    const PlannedSwing& sw = swings_[static_cast<std::size_t>(i)];
    if (sw.t_liftoff <= t && t < sw.t_touchdown) swinging[static_cast<std::size_t>(sw.leg)] = true;
  }
  // A stance foot is referenced where x0 has it; a swing starts where its foot last stood.
  for (std::size_t l = 0; l < kNumFeet; ++l) {
    if (!swinging[l]) stance_feet_[l] = kin.p_WF[l];
    plan.p_WF_initial[l] = stance_feet_[l];
    plan.normal_W_initial[l] = Vector3::UnitZ();
  }
  plan.schedule.Clear();
  for (int i = 0; i < num_swings_ && i < ModeSchedule::kMaxSwings; ++i) {
    const PlannedSwing& sw = swings_[static_cast<std::size_t>(i)];
    plan.schedule.AddSwing({sw.leg, sw.t_liftoff, sw.t_touchdown});
    TouchdownTarget& td = plan.touchdowns[static_cast<std::size_t>(i)];
    td.p_WF = sw.p_touchdown;
    td.normal_W = Vector3::UnitZ();
    td.has_region = false;
  }
  plan.swing_shape = {gait_.step_height_m, gait_.liftoff_velocity_mps, gait_.touchdown_velocity_mps};

  // Base: the first moving segment that ends after t (before it, Sample holds its start, which
  // is the pose of the holds in between).
  int seg = -1;
  for (int i = 1; i < num_waypoints_; ++i) {
    const Waypoint& a = waypoints_[static_cast<std::size_t>(i - 1)];
    const Waypoint& b = waypoints_[static_cast<std::size_t>(i)];
    if (b.t > t && b.t > a.t && (b.pose - a.pose).lpNorm<Eigen::Infinity>() > 1e-12) {
      seg = i;
      break;
    }
  }
  if (seg > 0) {
    const Waypoint& a = waypoints_[static_cast<std::size_t>(seg - 1)];
    const Waypoint& b = waypoints_[static_cast<std::size_t>(seg)];
    plan.base_begin = a.pose;
    plan.base_end = b.pose;
    plan.t_base_begin = a.t;
    plan.t_base_end = b.t;
  } else {
    // Holding: the pose at t (the last waypoint at or before t, or the first after it).
    int hold = 0;
    while (hold + 1 < num_waypoints_ && waypoints_[static_cast<std::size_t>(hold + 1)].t <= t) ++hold;
    plan.base_begin = waypoints_[static_cast<std::size_t>(hold)].pose;
    plan.base_end = plan.base_begin;
    plan.t_base_begin = t;
    plan.t_base_end = t + horizon_s_;
  }

  // Support polygon of the next (or current) swing, from shortly before its lift-off.
  ProbingSpec& probing = plan.probing;
  probing = ProbingSpec{};
  if (settings_.support_polygon && num_swings_ > 0) {
    const PlannedSwing& next = swings_[0];
    probing.leg = next.leg;
    probing.support_polygon_begin = next.t_liftoff - settings_.support_polygon_lead_s;
    probing.support_polygon_end = next.t_touchdown;
  }
}

void CrawlWalker::Publish(double t, SqpStatus status) {
  solution_.status = status;
  if (!IsUsable(status)) return;
  solution_.plan = problem_.plan;
  solution_.policy = solver_.policy();
  solution_.t_solved = t;
  solution_.finished = !walking_;
  ++solution_.sequence;
}

SqpStatus CrawlWalker::Step(double t, const StateVector& x0) {
  DropPast(t);
  if (stop_requested_) ApplyStop(t);
  if (stopping_ && num_swings_ == 0 && t >= t_stand_) {
    const bool there = (x0.segment<2>(idx::kBasePosition) - stand_xy_).norm() <= settings_.stop_tolerance_m;
    if (there || t >= t_stand_ + settings_.stop_shift_s) {
      walking_ = false;
      stopping_ = false;
    }
  }
  if (walking_ && !stopping_) {
    const double slot = gait_.stride_duration_s / 4.0;
    while (planned_end_ <= t + horizon_s_ + slot && PlanStride()) {
    }
  }
  RebuildPlan(t, x0);
  const SqpStatus status = solver_.Solve(t, x0);
  Publish(t, status);
  return status;
}

SqpStatus CrawlWalker::WarmUp(double t, const StateVector& x0, int iterations) {
  SqpStatus status = SqpStatus::kIterationLimit;
  for (int i = 0; i < iterations; ++i) status = Step(t, x0);
  return status;
}

}  // namespace surefoot::mpc
