#include "probing/probing_machine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "mpc/ocp/mode_schedule.h"
#include "model/support_polygon.h"

namespace surefoot::probing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// "Held until the machine says otherwise": the end of the last air segment and of the support
// polygon window lie this far ahead (any horizon ends long before).
constexpr double kFarAhead_s = 1e4;
constexpr int kFirstLeg = 3;  // RL: hind first, as the crawl (mpc/walk/crawl_walker.h)

void CheckPositive(double value, const char* field) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream msg;
  msg << field << " = " << value << " is out of range (allowed: > 0, finite)";
  throw std::invalid_argument(msg.str());
}

void CheckCount(int value, int max, const char* field) {
  if (value >= 0 && value <= max) return;
  std::ostringstream msg;
  msg << field << " = " << value << " is out of range (allowed: 0.." << max << ")";
  throw std::invalid_argument(msg.str());
}

Eigen::Matrix3d YawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Vector3::UnitZ()).toRotationMatrix();
}

// R_WB of a pose (p_WB, yaw, pitch, roll).
Eigen::Matrix3d RotationOf(const Vector6& pose) {
  return (Eigen::AngleAxisd(pose[3], Vector3::UnitZ()) * Eigen::AngleAxisd(pose[4], Vector3::UnitY()) *
          Eigen::AngleAxisd(pose[5], Vector3::UnitX()))
      .toRotationMatrix();
}

model::Triangle2 OtherFeet(const std::array<Vector3, kNumLegs>& feet, int leg) {
  model::Triangle2 tri;
  std::size_t k = 0;
  for (int i = 0; i < kNumLegs; ++i) {
    if (i != leg) tri[k++] = feet[static_cast<std::size_t>(i)].head<2>();
  }
  return tri;
}

}  // namespace

std::string_view ToString(LegPhase phase) {
  switch (phase) {
    case LegPhase::kStance: return "stance";
    case LegPhase::kPreOpt: return "pre_opt";
    case LegPhase::kSend: return "send";
    case LegPhase::kOpt: return "opt";
    case LegPhase::kMove: return "move";
    case LegPhase::kDetectContact: return "detect_contact";
    case LegPhase::kProbe: return "probe";
    case LegPhase::kProbeAround: return "probe_around";
    case LegPhase::kLegUp: return "leg_up";
    case LegPhase::kReturnSafe: return "return_safe";
  }
  return "unknown";
}

std::string_view ToString(ProbeVerdict verdict) {
  switch (verdict) {
    case ProbeVerdict::kSafe: return "safe";
    case ProbeVerdict::kCollapsed: return "collapsed";
    case ProbeVerdict::kNoContact: return "no_contact";
  }
  return "unknown";
}

std::string_view ToString(EventKind kind) {
  switch (kind) {
    case EventKind::kPhaseChanged: return "phase_changed";
    case EventKind::kCollapseDetected: return "collapse_detected";
    case EventKind::kStanceCollapse: return "stance_collapse";
    case EventKind::kReturnSafe: return "return_safe";
    case EventKind::kWalkStopped: return "walk_stopped";
    case EventKind::kPlanningFailed: return "planning_failed";
  }
  return "unknown";
}

std::string_view ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNone: return "none";
    case StopReason::kOperatorStop: return "operator stop";
    case StopReason::kOperatorReturnSafe: return "operator return-safe";
    case StopReason::kAlternativesExhausted: return "every alternative foothold failed";
    case StopReason::kPlanningFailed: return "the stride TO failed";
    case StopReason::kStanceCollapse: return "a stance foothold gave way";
    case StopReason::kNoSupport: return "no support: the base could not reach the support polygon";
    case StopReason::kAborted: return "aborted: the rt loop ended the walk";
    case StopReason::kSafeFootholdGone:
      return "no ground at the latest safe foothold: held up on three legs";
  }
  return "unknown";
}

ProbingSettings MakeProbingSettings(const config::ControllerConfig& config) {
  ProbingSettings s;
  s.probing = config.probing;
  s.gait = config.gait;
  s.min_support_margin_m = config.mpc.support_polygon_margin_m;
  s.stance_collapse_m = config.probing.collapse_displacement_m;
  const config::ProbingConfig& p = s.probing;
  CheckPositive(p.envelope_hold_s, "probing.envelope_hold_s");
  CheckPositive(p.alternative_spacing_m, "probing.alternative_spacing_m");
  CheckPositive(p.collapse_displacement_m, "probing.collapse_displacement_m");
  CheckPositive(p.max_leg_extension_m, "probing.max_leg_extension_m");
  CheckPositive(p.shift_duration_s, "probing.shift_duration_s");
  CheckPositive(p.swing_duration_s, "probing.swing_duration_s");
  CheckPositive(p.around_swing_duration_s, "probing.around_swing_duration_s");
  CheckPositive(p.descend_speed_mps, "probing.descend_speed_mps");
  CheckPositive(p.descend_depth_m, "probing.descend_depth_m");
  CheckPositive(p.blocked_contact_m, "probing.blocked_contact_m");
  CheckPositive(p.leg_up_duration_s, "probing.leg_up_duration_s");
  CheckPositive(p.planning_timeout_s, "probing.planning_timeout_s");
  CheckPositive(s.gait.target_distance_m, "gait.target_distance_m");
  CheckCount(p.alternative_footholds, 10, "probing.alternative_footholds");
  CheckCount(p.probe_around_points, 16, "probing.probe_around_points");
  CheckCount(p.stance_collapse_retakes, 10, "probing.stance_collapse_retakes");
  if (!(p.trusted_load_factor >= 0.0 && p.trusted_load_factor <= 10.0)) {
    std::ostringstream msg;
    msg << "probing.trusted_load_factor = " << p.trusted_load_factor
        << " is out of range (allowed: 0..10)";
    throw std::invalid_argument(msg.str());
  }
  return s;
}

ProbingMachine::ProbingMachine(const ProbingSettings& settings, const ProbingGeometry& geometry)
    : settings_(settings), geometry_(geometry) {
  order_ = mpc::CrawlLegOrder(kFirstLeg);
  for (Vector3& f : applied_) f.setConstant(kNaN);
}

// ---- commands -------------------------------------------------------------------------------

void ProbingMachine::Start(const ProbingInput& in, const Vector2& direction_B) {
  walking_ = true;
  finishing_ = false;
  stop_reason_ = StopReason::kNone;
  stop_requested_ = false;
  return_safe_requested_ = false;
  direction_B_ = Vector2::Zero();
  SetDirection(direction_B);
  heading_ = in.base_pose[3];
  order_index_ = 0;
  turns_in_stride_ = 0;
  leg_ = -1;
  sub_ = Sub::kNone;
  p_safe_ = in.p_WF;
  p_safe_prev_ = in.p_WF;
  trusted_load_.fill(std::numeric_limits<double>::infinity());
  trusted_load_prev_ = trusted_load_;
  collapsed_leg_ = -1;
  interrupted_leg_ = -1;
  returning_interrupted_ = false;
  retake_ = false;
  safe_attempt_.fill(-1);  // the start's footholds were not probed
  retake_attempt_.fill(-1);
  safe_target_id_.fill(0);
  stride_target_id_ = 0;
  resume_index_ = 0;
  retakes_in_stride_.fill(0);
  p_turn_start_ = in.p_WF;
  num_reports_ = 0;
  num_events_ = 0;
  motion_ = MotionPlan{};
  motion_.base_begin = in.base_pose;
  motion_.base_end = StandingPose(in, in.p_WF);
  motion_.t_base_begin = in.t;
  motion_.t_base_end = in.t + settings_.probing.shift_duration_s;
  ++motion_.revision;
  status_.active = true;
  status_.phase.fill(LegPhase::kStance);
  status_.trusted_load_n = trusted_load_;
  status_.probing_leg = -1;
  status_.stop_reason = StopReason::kNone;
}

void ProbingMachine::SetDirection(const Vector2& direction_B) {
  if (!direction_B.allFinite()) return;
  const double norm = direction_B.norm();
  direction_B_ = norm > 1e-9 ? Vector2(direction_B / norm) : Vector2::Zero();
}

void ProbingMachine::Abort(double /*t*/) {
  walking_ = false;
  finishing_ = false;
  leg_ = -1;
  sub_ = Sub::kNone;
  if (stop_reason_ == StopReason::kNone) stop_reason_ = StopReason::kAborted;
  status_.stop_reason = stop_reason_;
  status_.active = false;
  status_.phase.fill(LegPhase::kStance);
  status_.probing_leg = -1;
  ClearProbing();
}

void ProbingMachine::RequestStop(bool return_safe) {
  if (!walking_) return;
  stop_requested_ = true;
  return_safe_requested_ = return_safe_requested_ || return_safe;
}

// ---- the step -------------------------------------------------------------------------------

void ProbingMachine::Step(const ProbingInput& in, const StrideResponse* response) {
  num_reports_ = 0;
  num_events_ = 0;
  if (!walking_) return;
  if (finishing_) {
    if (in.t >= motion_.t_base_end) {
      walking_ = false;
      status_.active = false;
    }
    return;
  }
  if (stop_requested_) HandleStopRequest(in);
  if (!finishing_) CheckStanceCollapse(in);
  if (finishing_) return;
  if (leg_ < 0 && stop_reason_ == StopReason::kNone) BeginTurn(in);

  if (leg_ >= 0) {
    switch (phase(leg_)) {
      case LegPhase::kOpt:
        TakeResponse(in, response);
        break;
      case LegPhase::kMove: {
        if (ReadyToLift(in)) {
          LiftOff(in, p_probe_, LegPhase::kDetectContact);
        } else if (in.t > motion_.t_base_end + settings_.support_timeout_s) {
          if (attempt_ > 0) {
            StartReturnSafe(in, StopReason::kNoSupport);
          } else {
            Finish(in, StopReason::kNoSupport);
          }
        }
        break;
      }
      case LegPhase::kDetectContact:
        UpdateAir(in);
        break;
      case LegPhase::kReturnSafe:
        if (sub_ != Sub::kShift) {
          UpdateAir(in);
        } else if (ReadyToLift(in) || in.t > motion_.t_base_end + settings_.support_timeout_s) {
          // (After the timeout the foot goes anyway: staying on ground that gives way is worse.)
          LiftOff(in, p_probe_, LegPhase::kReturnSafe);
        }
        break;
      case LegPhase::kProbe:
        UpdatePress(in);
        break;
      case LegPhase::kProbeAround:
        if (sub_ == Sub::kPress) {
          UpdatePress(in);
        } else {
          UpdateAir(in);
        }
        break;
      case LegPhase::kLegUp:
        if (in.t >= t_sub_ + settings_.probing.leg_up_duration_s) {
          if (stop_reason_ != StopReason::kNone) break;  // held up: stranded (see UpdateAir)
          if (attempt_ < num_alternatives_) {
            ++attempt_;
            ++alternatives_used_;
            point_ = 0;
            Send(in);
          } else {
            StartReturnSafe(in, StopReason::kAlternativesExhausted);
          }
        }
        break;
      case LegPhase::kStance:
      case LegPhase::kPreOpt:
      case LegPhase::kSend:
        break;
    }
  }

  status_.probing_leg = leg_;
  status_.trusted_load_n = trusted_load_;
  status_.f_probe_W.setConstant(kNaN);
  if (leg_ >= 0 && sub_ == Sub::kPress) {
    for (int i = 0; i < motion_.num_forces; ++i) {
      const mpc::ProbingForceSegment& seg = motion_.forces[static_cast<std::size_t>(i)];
      if (in.t >= seg.t_begin && in.t < seg.t_end) status_.f_probe_W = seg.f_W;
    }
  }
}

// ---- phases ---------------------------------------------------------------------------------

void ProbingMachine::BeginTurn(const ProbingInput& in) {
  leg_ = order_[static_cast<std::size_t>(order_index_)];
  attempt_ = 0;
  point_ = 0;
  num_alternatives_ = 0;
  p_turn_start_ = in.p_WF;
  Enter(leg_, LegPhase::kPreOpt, in.t);
  PreOpt(in);
  Send(in);
}

void ProbingMachine::PreOpt(const ProbingInput& in) {
  if (turns_in_stride_ == 0 && !retake_) {
    Vector6 target = StandingPose(in, in.p_WF);
    target.head<3>() += settings_.gait.target_distance_m * WalkDirectionW(target[3]);
    // Height and attitude on the surface plane at the target.
    const Vector3 ground = OnPlane(in, target.head<3>());
    target[2] = ground.z() - geometry_.foot_radius + settings_.gait.nominal_height_m;
    stride_target_ = target;
    ++stride_target_id_;
  }
  const Eigen::Matrix3d R = RotationOf(stride_target_);
  for (int i = 0; i < kNumLegs; ++i) {
    const auto l = static_cast<std::size_t>(i);
    p_ref_[l] = OnPlane(in, stride_target_.head<3>() + R * geometry_.p_BF_nominal[l]);
  }
}

void ProbingMachine::Send(const ProbingInput& in) {
  Enter(leg_, LegPhase::kSend, in.t);
  const auto l = static_cast<std::size_t>(leg_);
  p_probe_ = attempt_ == 0 ? p_ref_[l] : alternatives_[static_cast<std::size_t>(attempt_ - 1)];
  request_.id += 1;
  request_.t0 = in.t;
  request_.leg = leg_;
  request_.target_pose = stride_target_;
  request_.p_ref_WF = p_ref_;
  request_.p_ref_WF[l] = p_probe_;
  request_.normal_W = in.normal_W;
  t_request_ = in.t;
  Enter(leg_, LegPhase::kOpt, in.t);
}

void ProbingMachine::TakeResponse(const ProbingInput& in, const StrideResponse* response) {
  const bool arrived = response != nullptr && response->id == request_.id;
  if (!arrived && in.t - t_request_ <= settings_.probing.planning_timeout_s) return;
  if (!arrived || !response->usable()) {
    Emit({in.t, EventKind::kPlanningFailed, leg_, phase(leg_), phase(leg_), StopReason::kPlanningFailed});
    if (attempt_ > 0) {
      StartReturnSafe(in, StopReason::kPlanningFailed);  // the foot is held up
    } else {
      Finish(in, StopReason::kPlanningFailed);
    }
    return;
  }
  response_ = *response;
  const mpc::GrfEnvelope& envelope = response_.result.envelope;
  p_probe_ = envelope.p_WF;  // the TO's touch-down (blind: the reference; with the VFA: adapted)
  const mpc::TouchdownTarget& target = response_.targets[static_cast<std::size_t>(leg_)];
  if (target.has_region && (target.region.A * p_probe_ + target.region.b).minCoeff() < 0.0) {
    // The TO's relaxed barrier let its touch-down leave the safe region: the VFA's own foothold,
    // which lies inside it, is probed instead.
    p_probe_ = target.p_WF;
  }
  status_.envelope_min_W = envelope.f_min_W();
  status_.envelope_max_W = envelope.f_max_W();
  if (attempt_ == 0) {
    const Vector3 ahead = WalkDirectionW(stride_target_[3]);
    num_alternatives_ = std::min(settings_.probing.alternative_footholds,
                                 static_cast<int>(alternatives_.size()));
    for (int k = 0; k < num_alternatives_; ++k) {
      alternatives_[static_cast<std::size_t>(k)] =
          OnPlane(in, p_probe_ + (k + 1) * settings_.probing.alternative_spacing_m * ahead);
    }
    const auto l = static_cast<std::size_t>(leg_);
    if (retake_ && retake_attempt_[l] > 0) {
      // A retake has the interrupted turn's stride target, so the same footholds: it goes on
      // after the one that gave way, as after a collapse under the probe (one more alternative
      // used: those before it were counted in the turn that tried them; the probe reports show
      // the attempt).
      const int from = retake_attempt_[l];
      retake_attempt_[l] = -1;
      if (from > num_alternatives_) {
        Finish(in, StopReason::kAlternativesExhausted);  // the foot is on its safe foothold
        return;
      }
      attempt_ = from;
      ++alternatives_used_;
      point_ = 0;
      Send(in);
      return;
    }
  }
  sequence_ = mpc::MakeProbingSequence(envelope, in.t, settings_.probing);
  StartMove(in);
}

void ProbingMachine::StartMove(const ProbingInput& in) {
  Enter(leg_, LegPhase::kMove, in.t);
  sub_ = Sub::kShift;
  t_sub_ = in.t;
  // From the base pose the MPC follows now to the standing pose over the current feet (at the
  // height and attitude of the surface), moved so that the CoM is support_margin_m inside the
  // other three feet's triangle, at its point nearest the foothold to probe.
  const Vector6 pose = BasePoseAt(in.t);
  const Vector6 support = SupportPose(in, p_probe_, settings_.probing.support_margin_m);
  const double shift = (support - pose).head<3>().norm();
  const double t_end = in.t + (shift > 1e-3 ? settings_.probing.shift_duration_s : 0.0);
  motion_.base_begin = pose;
  motion_.base_end = support;
  motion_.t_base_begin = in.t;
  motion_.t_base_end = t_end;
  motion_.support_leg = leg_;
  motion_.sp_begin = std::max(in.t, t_end - settings_.support_polygon_lead_s);
  motion_.sp_end = in.t + kFarAhead_s;
  ++motion_.revision;
}

void ProbingMachine::SetAirPath(double t, const Vector3& p_from, const Vector3& p_target,
                                double duration, const mpc::SwingShape& shape,
                                const Vector3& normal) {
  const config::ProbingConfig& p = settings_.probing;
  const Vector3 p_aim = p_target - p.press_depth_m * normal;
  const Vector3 p_deep = p_target - std::max(p.descend_depth_m, p.press_depth_m) * normal;
  motion_.air_leg = leg_;
  motion_.num_air = 0;
  auto add = [this, t](double t0, double t1, const Vector3& a, const Vector3& b,
                       const mpc::SwingShape& sh) {
    motion_.air[static_cast<std::size_t>(motion_.num_air++)] =
        AirSegment{t0, t1, a, b, sh, t0 > t, /*has_region=*/false, {}};
  };
  add(t, t + duration, p_from, p_aim, shape);
  double t_deep = t + duration;
  const double depth = (p_deep - p_aim).norm();
  if (depth > 1e-6) {
    const double v = p.descend_speed_mps;
    const double t1 = t_deep + depth / v;
    add(t_deep, t1, p_aim, p_deep, mpc::SwingShape{0.0, -v, -v});
    t_deep = t1;
  }
  add(t_deep, t + kFarAhead_s, p_deep, p_deep, mpc::SwingShape{0.0, 0.0, 0.0});
  t_deepest_ = t_deep;
  p_deepest_ = p_deep;
  ++motion_.revision;
}

void ProbingMachine::HoldAt(double t, const Vector3& p) {
  motion_.air_leg = leg_;
  motion_.num_air = 1;
  motion_.air[0] = {t, t + kFarAhead_s, p, p, mpc::SwingShape{0.0, 0.0, 0.0}, false, false, {}};
  ++motion_.revision;
}

void ProbingMachine::LiftOff(const ProbingInput& in, const Vector3& p_target, LegPhase phase) {
  Enter(leg_, phase, in.t);
  const auto l = static_cast<std::size_t>(leg_);
  // From the held point when the foot is up already, else from where it stands.
  const bool held = motion_.air_leg == leg_ && motion_.num_air > 0;
  const Vector3 p_from = held ? motion_.air[static_cast<std::size_t>(motion_.num_air - 1)].p_end
                              : in.p_WF[l];
  const bool around = phase == LegPhase::kProbeAround;
  const config::GaitConfig& g = settings_.gait;
  const mpc::SwingShape shape{around ? settings_.probing.around_step_height_m : g.step_height_m,
                              g.liftoff_velocity_mps, g.touchdown_velocity_mps};
  const double duration =
      around ? settings_.probing.around_swing_duration_s : settings_.probing.swing_duration_s;
  sub_ = Sub::kAir;
  t_sub_ = in.t;
  t_liftoff_ = in.t;
  p_liftoff_ = p_from;
  airborne_ = held;
  p_target_ = p_target;
  motion_.num_forces = 0;
  motion_.probing_leg_untrusted = false;
  SetAirPath(in.t, p_from, p_target, duration, shape, in.normal_W);
  // The way to the probing foothold carries its safe region (the VFA's; none when blind).
  const mpc::TouchdownTarget& target = response_.targets[l];
  if (phase == LegPhase::kDetectContact && target.has_region) {
    for (int i = 0; i < motion_.num_air; ++i) {
      AirSegment& seg = motion_.air[static_cast<std::size_t>(i)];
      seg.has_region = true;
      seg.region = target.region;
    }
  }
}

void ProbingMachine::UpdateAir(const ProbingInput& in) {
  const auto l = static_cast<std::size_t>(leg_);
  // A contact flag still (or again) set near the lift-off point is not a touch-down: it counts
  // once the foot has risen clear of its lift-off point, or has covered part of its way in part
  // of its time (a foot stopped early by an obstacle).
  airborne_ = airborne_ ||
              (in.p_WF[l] - p_liftoff_).dot(in.normal_W) >= settings_.airborne_clearance_m;
  const double swing = motion_.air[0].t_end - motion_.air[0].t_begin;
  const double way = (p_target_ - p_liftoff_).head<2>().norm();
  const double moved = (in.p_WF[l] - p_liftoff_).head<2>().norm();
  const bool flagged =
      in.in_contact[l] &&
      (airborne_ || (in.t - t_liftoff_ >= settings_.contact_after_fraction * swing &&
                     moved >= settings_.contact_after_fraction * way));
  const bool over_extended = in.extension_m[l] >= settings_.probing.max_leg_extension_m;
  const bool bottomed = in.t >= t_deepest_ + settings_.no_contact_dwell_s;
  // A foot still held well above the deepest point of its descent once the descent has ended
  // and dwelt is standing on something, whatever the contact flag says: a blocked swing foot
  // pushes only what the swing's stiffness gives, which may stay under the contact threshold.
  // (A foot in the air has caught up with its reference by then.)
  const bool blocked = bottomed && !over_extended &&
                       (in.p_WF[l] - p_deepest_).dot(in.normal_W) >=
                           settings_.probing.blocked_contact_m;
  const bool contact = flagged || blocked;
  const int n_around = settings_.probing.probe_around_points;
  if (contact) {
    p_contact_ = in.p_WF[l];
    motion_.air_leg = -1;
    motion_.num_air = 0;
    ++motion_.revision;
    if (phase(leg_) == LegPhase::kReturnSafe) {
      if (returning_interrupted_) {
        // The kept-down foot is back on its safe foothold: what follows is decided for the
        // collapsed leg, as after its own return.
        returning_interrupted_ = false;
        Enter(leg_, LegPhase::kStance, in.t);
        leg_ = collapsed_leg_;
      }
      if (collapsed_leg_ >= 0 && collapsed_leg_ != leg_) {
        StartRecovery(in);
      } else if (leg_ == collapsed_leg_ && interrupted_leg_ >= 0) {
        StartInterruptedReturn(in);
      } else if (leg_ == collapsed_leg_ && stop_reason_ == StopReason::kStanceCollapse &&
                 retakes_in_stride_[static_cast<std::size_t>(leg_)] <
                     settings_.probing.stance_collapse_retakes) {
        ResumeAfterRecovery(in);
      } else {
        Finish(in, stop_reason_);
      }
    } else if (point_ == n_around + 1) {
      LegDone(in, p_contact_);
    } else {
      StartPress(in);
    }
    return;
  }
  if (!over_extended && !bottomed) return;
  if (phase(leg_) == LegPhase::kReturnSafe) {
    // The safe foothold is gone: keep the foot up on three legs and stop (the operator decides).
    Emit({in.t, EventKind::kWalkStopped, leg_, phase(leg_), phase(leg_),
          StopReason::kSafeFootholdGone});
    stop_reason_ = StopReason::kSafeFootholdGone;
    status_.stop_reason = stop_reason_;
    Enter(leg_, LegPhase::kLegUp, in.t);
    sub_ = Sub::kLift;
    t_sub_ = in.t;
    HoldAt(in.t, LegUpPoint(leg_));
    return;
  }
  if (point_ != n_around + 1) Report(in, ProbeVerdict::kNoContact);
  FootholdFailed(in, ProbeVerdict::kNoContact);
}

void ProbingMachine::StartPress(const ProbingInput& in) {
  if (point_ == 0) Enter(leg_, LegPhase::kProbe, in.t);
  sub_ = Sub::kPress;
  t_sub_ = in.t;
  // The CoM towards the pressing foot, as far as the support polygon and the other feet's trusted
  // loads allow (should this foothold give way, they carry the robot alone), while it settles.
  motion_.base_begin = BasePoseAt(in.t);
  motion_.base_end = SupportPose(in, p_contact_, settings_.probing.probe_support_margin_m);
  motion_.t_base_begin = in.t;
  motion_.t_base_end = in.t + std::max(settings_.probing.settle_s, 1e-3);
  sequence_ = mpc::MakeProbingSequence(response_.result.envelope, in.t + settings_.probing.settle_s,
                                       settings_.probing);
  for (std::size_t i = 0; i < sequence_.segments.size(); ++i) motion_.forces[i] = sequence_.segments[i];
  motion_.num_forces = kNumEnvelopeForces;
  motion_.probing_leg_untrusted = true;
  ++motion_.revision;
  holds_done_ = 0;
  max_displacement_ = 0.0;
  hold_force_sum_.setZero();
  hold_samples_ = 0;
  for (Vector3& f : applied_) f.setConstant(kNaN);
}

void ProbingMachine::UpdatePress(const ProbingInput& in) {
  const auto l = static_cast<std::size_t>(leg_);
  max_displacement_ = std::max(max_displacement_, (in.p_WF[l] - p_contact_).norm());
  // What a hold applied: the estimated force averaged over the hold's second half, once the MPC's
  // change from the previous force is over. Not the sample at the hold's end: there the MPC has
  // already gone on to the next force, or, after the last (the heaviest), released the foot.
  while (holds_done_ < kNumEnvelopeForces) {
    const mpc::ProbingForceSegment& seg = sequence_.segments[static_cast<std::size_t>(holds_done_)];
    if (in.t < seg.t_end) {
      if (in.t >= 0.5 * (seg.t_begin + seg.t_end)) {
        hold_force_sum_ += in.f_WF[l];
        ++hold_samples_;
      }
      break;
    }
    applied_[static_cast<std::size_t>(holds_done_++)] =
        hold_samples_ > 0 ? Vector3(hold_force_sum_ / static_cast<double>(hold_samples_))
                          : in.f_WF[l];
    hold_force_sum_.setZero();
    hold_samples_ = 0;
  }
  if (max_displacement_ > settings_.probing.collapse_displacement_m) {
    Report(in, ProbeVerdict::kCollapsed);
    Emit({in.t, EventKind::kCollapseDetected, leg_, phase(leg_), phase(leg_), StopReason::kNone});
    FootholdFailed(in, ProbeVerdict::kCollapsed);
  } else if (holds_done_ == kNumEnvelopeForces) {
    Report(in, ProbeVerdict::kSafe);
    PointDone(in);
  }
}

void ProbingMachine::PointDone(const ProbingInput& in) {
  const int n = settings_.probing.probe_around_points;
  motion_.num_forces = 0;
  motion_.probing_leg_untrusted = false;
  if (point_ == 0) {
    p_foothold_contact_ = p_contact_;
    // What the foothold was shown to hold: the largest normal force of the holds.
    probed_load_ = LargestHeldNormal(in.normal_W);
    if (n == 0) {
      LegDone(in, p_contact_);
      return;
    }
  }
  if (point_ < n) {
    ++point_;
    // Front, back, left, right for four points; otherwise evenly around, starting in front.
    static constexpr std::array<double, 4> kFour{0.0, std::numbers::pi, 0.5 * std::numbers::pi,
                                                 -0.5 * std::numbers::pi};
    const double angle = n == 4 ? kFour[static_cast<std::size_t>(point_ - 1)]
                                : 2.0 * std::numbers::pi * (point_ - 1) / n;
    const Vector3 front = WalkDirectionW(stride_target_[3]);
    const Vector3 left = in.normal_W.cross(front).normalized();
    const Vector3 offset = settings_.probing.probe_around_radius_m *
                           (std::cos(angle) * front + std::sin(angle) * left);
    LiftOff(in, OnPlane(in, p_foothold_contact_ + offset), LegPhase::kProbeAround);
  } else {
    point_ = n + 1;  // back onto the foothold
    LiftOff(in, p_foothold_contact_, LegPhase::kProbeAround);
  }
}

void ProbingMachine::FootholdFailed(const ProbingInput& in, ProbeVerdict verdict) {
  if (point_ >= 1) ++probe_around_failures_;
  if (verdict == ProbeVerdict::kCollapsed) ++status_.collapses;
  StartLegUp(in);
}

void ProbingMachine::StartLegUp(const ProbingInput& in) {
  Enter(leg_, LegPhase::kLegUp, in.t);
  sub_ = Sub::kLift;
  t_sub_ = in.t;
  const auto l = static_cast<std::size_t>(leg_);
  const bool held = motion_.air_leg == leg_ && motion_.num_air > 0;
  const Vector3 p_from =
      held ? motion_.air[static_cast<std::size_t>(motion_.num_air - 1)].p_end : in.p_WF[l];
  const Vector3 p_up = LegUpPoint(leg_);
  motion_.num_forces = 0;
  motion_.probing_leg_untrusted = false;
  motion_.air_leg = leg_;
  motion_.num_air = 2;
  const double t_up = in.t + settings_.probing.leg_up_duration_s;
  motion_.air[0] = {in.t, t_up, p_from, p_up,
                    mpc::SwingShape{0.0, settings_.gait.liftoff_velocity_mps, 0.0}, false, false,
                    {}};
  motion_.air[1] = {t_up, in.t + kFarAhead_s, p_up, p_up, mpc::SwingShape{0.0, 0.0, 0.0}, false,
                    false, {}};
  ++motion_.revision;
}

void ProbingMachine::StartReturnSafe(const ProbingInput& in, StopReason reason) {
  if (stop_reason_ == StopReason::kNone) stop_reason_ = reason;
  status_.stop_reason = stop_reason_;
  ++return_safe_count_;
  Emit({in.t, EventKind::kReturnSafe, leg_, phase(leg_), LegPhase::kReturnSafe, reason});
  LiftOff(in, p_safe_[static_cast<std::size_t>(leg_)], LegPhase::kReturnSafe);
}

void ProbingMachine::LegDone(const ProbingInput& in, const Vector3& p_foothold) {
  const auto l = static_cast<std::size_t>(leg_);
  p_safe_prev_[l] = p_safe_[l];
  p_safe_[l] = p_foothold;
  safe_attempt_[l] = attempt_;
  safe_target_id_[l] = stride_target_id_;
  retake_attempt_[l] = -1;
  trusted_load_prev_[l] = trusted_load_[l];
  trusted_load_[l] = probed_load_;
  Enter(leg_, LegPhase::kStance, in.t);
  leg_ = -1;
  sub_ = Sub::kNone;
  ClearProbing();
  if (retake_) {
    // The turn the stance collapse interrupted comes next; the stride's count is unchanged.
    retake_ = false;
    order_index_ = resume_index_;
    return;
  }
  order_index_ = (order_index_ + 1) % kNumLegs;
  if (++turns_in_stride_ == kNumLegs) {
    turns_in_stride_ = 0;
    ++status_.strides;
    retakes_in_stride_.fill(0);
  }
}

void ProbingMachine::Finish(const ProbingInput& in, StopReason reason) {
  if (stop_reason_ == StopReason::kNone) stop_reason_ = reason;
  status_.stop_reason = stop_reason_;
  Emit({in.t, EventKind::kWalkStopped, leg_, leg_ >= 0 ? phase(leg_) : LegPhase::kStance,
        LegPhase::kStance, stop_reason_});
  for (int i = 0; i < kNumLegs; ++i) Enter(i, LegPhase::kStance, in.t);
  leg_ = -1;
  sub_ = Sub::kNone;
  ClearProbing();
  StandOverFeet(in);
  finishing_ = true;
}

void ProbingMachine::HandleStopRequest(const ProbingInput& in) {
  stop_requested_ = false;
  const StopReason reason =
      return_safe_requested_ ? StopReason::kOperatorReturnSafe : StopReason::kOperatorStop;
  return_safe_requested_ = false;
  if (stop_reason_ != StopReason::kNone) return;  // already stopping
  if (leg_ < 0) {
    Finish(in, reason);
    return;
  }
  switch (phase(leg_)) {
    case LegPhase::kStance:
    case LegPhase::kPreOpt:
    case LegPhase::kSend:
    case LegPhase::kOpt:
    case LegPhase::kMove:
      // The foot has not left its safe foothold yet, unless an earlier attempt failed.
      if (attempt_ == 0) {
        Finish(in, reason);
      } else {
        StartReturnSafe(in, reason);
      }
      break;
    case LegPhase::kDetectContact:
    case LegPhase::kProbe:
    case LegPhase::kProbeAround:
    case LegPhase::kLegUp:
      StartReturnSafe(in, reason);
      break;
    case LegPhase::kReturnSafe:
      stop_reason_ = reason;
      status_.stop_reason = reason;
      break;
  }
}

void ProbingMachine::StartRecovery(const ProbingInput& in) {
  if (leg_ >= 0) Enter(leg_, LegPhase::kStance, in.t);
  leg_ = collapsed_leg_;
  const auto l = static_cast<std::size_t>(leg_);
  retake_attempt_[l] = safe_target_id_[l] == stride_target_id_ ? safe_attempt_[l] + 1 : -1;
  p_safe_[l] = p_safe_prev_[l];  // the foothold it goes back to
  trusted_load_[l] = trusted_load_prev_[l];
  ++return_safe_count_;
  Emit({in.t, EventKind::kReturnSafe, leg_, phase(leg_), LegPhase::kReturnSafe, StopReason::kStanceCollapse});
  ShiftThenReturn(in, p_safe_[l]);
}

void ProbingMachine::StartInterruptedReturn(const ProbingInput& in) {
  Enter(leg_, LegPhase::kStance, in.t);  // the collapsed foot stands again
  leg_ = interrupted_leg_;
  interrupted_leg_ = -1;
  returning_interrupted_ = true;
  trusted_load_[static_cast<std::size_t>(leg_)] = interrupted_trust_;  // back where it was trusted
  ++return_safe_count_;
  Emit({in.t, EventKind::kReturnSafe, leg_, phase(leg_), LegPhase::kReturnSafe, StopReason::kStanceCollapse});
  ShiftThenReturn(in, p_safe_[static_cast<std::size_t>(leg_)]);
}

void ProbingMachine::ShiftThenReturn(const ProbingInput& in, const Vector3& p_target) {
  Enter(leg_, LegPhase::kReturnSafe, in.t);
  ClearProbing();
  // First the base into the triangle of the other three, as MOVE does.
  sub_ = Sub::kShift;
  t_sub_ = in.t;
  p_probe_ = p_target;
  const Vector6 pose = BasePoseAt(in.t);
  motion_.base_begin = pose;
  motion_.base_end = SupportPose(in, p_probe_, settings_.probing.support_margin_m);
  motion_.t_base_begin = in.t;
  motion_.t_base_end = in.t + settings_.probing.shift_duration_s;
  motion_.support_leg = leg_;
  // As in MOVE: the constraint starts shortly before the lift-off, not while the CoM is still
  // outside the triangle it is moving into (an active barrier that far out swamps the MPC).
  motion_.sp_begin = std::max(in.t, motion_.t_base_end - settings_.support_polygon_lead_s);
  motion_.sp_end = in.t + kFarAhead_s;
  ++motion_.revision;
}

void ProbingMachine::ResumeAfterRecovery(const ProbingInput& in) {
  const auto l = static_cast<std::size_t>(leg_);
  ++retakes_in_stride_[l];
  ++stance_retakes_;
  Enter(leg_, LegPhase::kStance, in.t);
  // The interrupted turn (its LegDone never came); during a retake, the one that retake
  // interrupted.
  if (!retake_) resume_index_ = order_index_;
  for (int i = 0; i < kNumLegs; ++i) {
    if (order_[static_cast<std::size_t>(i)] == leg_) order_index_ = i;
  }
  retake_ = true;
  leg_ = -1;
  sub_ = Sub::kNone;
  collapsed_leg_ = -1;
  stop_reason_ = StopReason::kNone;
  status_.stop_reason = StopReason::kNone;
  ClearProbing();
  StandOverFeet(in);  // as when a walk stops; the retake's move follows
}

bool ProbingMachine::ReadyToLift(const ProbingInput& in) const {
  const double margin = model::CalcSupportMargin(OtherFeet(in.p_WF, leg_), in.p_WCm.head<2>());
  return in.t >= motion_.t_base_end && margin >= settings_.min_support_margin_m;
}

double ProbingMachine::StanceFootMotion(const std::array<Vector3, kNumLegs>& p_WF, int i) const {
  // Measured against the other stance feet, not in the odometry frame alone: when the probed
  // foothold gives way the base lurches and its position estimate jumps, which moves every
  // estimated foot alike. Foot i's own motion is its displacement less the other stance feet's
  // mean displacement (a foot j that moved d shows as d / 2 at most on each other foot).
  const auto l = static_cast<std::size_t>(i);
  Vector3 common = Vector3::Zero();
  int others = 0;
  for (int j = 0; j < kNumLegs; ++j) {
    if (j == i || j == leg_) continue;
    const auto k = static_cast<std::size_t>(j);
    common += p_WF[k] - p_turn_start_[k];
    ++others;
  }
  if (others > 0) common /= others;
  return (p_WF[l] - p_turn_start_[l] - common).norm();
}

void ProbingMachine::CheckStanceCollapse(const ProbingInput& in) {
  if (leg_ < 0 || stop_reason_ != StopReason::kNone) return;
  for (int i = 0; i < kNumLegs; ++i) {
    if (i == leg_) continue;
    if (StanceFootMotion(in.p_WF, i) <= settings_.stance_collapse_m) continue;
    Emit({in.t, EventKind::kStanceCollapse, i, phase(i), phase(i), StopReason::kStanceCollapse});
    collapsed_leg_ = i;
    const LegPhase p = phase(leg_);
    const bool foot_moved = attempt_ > 0 || p == LegPhase::kDetectContact || p == LegPhase::kProbe ||
                            p == LegPhase::kProbeAround || p == LegPhase::kLegUp;
    const bool pressing =
        (p == LegPhase::kProbe || p == LegPhase::kProbeAround) && sub_ == Sub::kPress;
    if (p == LegPhase::kReturnSafe) {
      stop_reason_ = StopReason::kStanceCollapse;  // the recovery follows its touch-down
      status_.stop_reason = stop_reason_;
    } else if (pressing) {
      // The pressing foot stands on ground that has held what it was pressed with so far; lifted
      // now, it would leave the robot on the sinking foot and two others. It stays down as a
      // support, the press released, trusted with what it held; the sinking foot goes back
      // first, then this one to its own safe foothold.
      stop_reason_ = StopReason::kStanceCollapse;
      status_.stop_reason = stop_reason_;
      const auto l = static_cast<std::size_t>(leg_);
      interrupted_trust_ = trusted_load_[l];
      trusted_load_[l] =
          std::max({0.0, in.f_WF[l].dot(in.normal_W), LargestHeldNormal(in.normal_W)});
      interrupted_leg_ = leg_;
      StartRecovery(in);
    } else if (foot_moved) {
      StartReturnSafe(in, StopReason::kStanceCollapse);
    } else {
      stop_reason_ = StopReason::kStanceCollapse;
      status_.stop_reason = stop_reason_;
      StartRecovery(in);
    }
    return;
  }
}

// ---- bookkeeping ----------------------------------------------------------------------------

void ProbingMachine::Enter(int leg, LegPhase phase, double t) {
  const auto l = static_cast<std::size_t>(leg);
  if (status_.phase[l] == phase) return;
  Emit({t, EventKind::kPhaseChanged, leg, status_.phase[l], phase, StopReason::kNone});
  status_.phase[l] = phase;
}

void ProbingMachine::Emit(const Event& event) {
  if (num_events_ >= kMaxEvents) {
    ++dropped_events_;
    return;
  }
  events_[static_cast<std::size_t>(num_events_++)] = event;
}

void ProbingMachine::Report(const ProbingInput& in, ProbeVerdict verdict) {
  ++status_.probes;
  if (num_reports_ >= kMaxReports) return;
  ProbeReport& r = reports_[static_cast<std::size_t>(num_reports_++)];
  r.t_s = in.t;
  r.leg = leg_;
  r.stride = status_.strides;
  r.attempt = attempt_;
  r.point = point_;
  r.p_target_WF = p_target_;
  r.p_WF = verdict == ProbeVerdict::kNoContact ? p_target_ : p_contact_;
  for (std::size_t i = 0; i < sequence_.segments.size(); ++i) r.envelope_W[i] = sequence_.segments[i].f_W;
  r.applied_W = applied_;
  r.forces_applied = verdict == ProbeVerdict::kNoContact ? 0 : holds_done_;
  if (verdict == ProbeVerdict::kNoContact) {
    for (Vector3& f : r.applied_W) f.setConstant(kNaN);
  }
  r.displacement_m = verdict == ProbeVerdict::kNoContact ? 0.0 : max_displacement_;
  r.verdict = verdict;
}

double ProbingMachine::LargestHeldNormal(const Vector3& normal_W) const {
  double largest = 0.0;
  for (const Vector3& f : applied_) {  // the holds not completed yet are NaN (StartPress)
    const double normal = f.dot(normal_W);
    if (std::isfinite(normal)) largest = std::max(largest, normal);
  }
  return largest;
}

void ProbingMachine::ClearProbing() {
  motion_.air_leg = -1;
  motion_.num_air = 0;
  motion_.support_leg = -1;
  motion_.num_forces = 0;
  motion_.probing_leg_untrusted = false;
  ++motion_.revision;
}

// ---- geometry -------------------------------------------------------------------------------

Vector3 ProbingMachine::OnPlane(const ProbingInput& in, const Vector3& p) const {
  const Vector3& n = in.normal_W;
  const Vector3& o = in.plane_point_W;
  Vector3 q = p;
  q.z() = o.z() - (n.x() * (p.x() - o.x()) + n.y() * (p.y() - o.y())) / n.z();
  return q;
}

Vector3 ProbingMachine::WalkDirectionW(double yaw) const {
  return YawRotation(yaw) * Vector3(direction_B_.x(), direction_B_.y(), 0.0);
}

Vector6 ProbingMachine::StandingPose(const ProbingInput& in,
                                     const std::array<Vector3, kNumLegs>& feet) const {
  // The walk's heading, not the current yaw: the base reference holds it, so that a yaw that
  // drifts during the turns is corrected instead of becoming the next reference.
  const double yaw = heading_;
  Vector2 centre = Vector2::Zero();
  Vector2 nominal = Vector2::Zero();
  for (int i = 0; i < kNumLegs; ++i) {
    centre += 0.25 * feet[static_cast<std::size_t>(i)].head<2>();
    nominal += 0.25 * geometry_.p_BF_nominal[static_cast<std::size_t>(i)].head<2>();
  }
  Vector6 pose;
  pose.head<2>() = centre - (YawRotation(yaw) * Vector3(nominal.x(), nominal.y(), 0.0)).head<2>();
  const Vector3 ground = OnPlane(in, Vector3(pose[0], pose[1], 0.0));
  pose[2] = ground.z() - geometry_.foot_radius + settings_.gait.nominal_height_m;
  // Pitch and roll of a frame whose z axis is the surface normal, at this yaw.
  const Vector3 n = YawRotation(-yaw) * in.normal_W.normalized();
  pose[3] = yaw;
  pose[4] = std::atan2(n.x(), n.z());
  pose[5] = -std::asin(std::clamp(n.y(), -1.0, 1.0));
  return pose;
}

Vector6 ProbingMachine::BasePoseAt(double t) const {
  const double duration = motion_.t_base_end - motion_.t_base_begin;
  const double s = duration > 0.0 ? std::clamp((t - motion_.t_base_begin) / duration, 0.0, 1.0) : 1.0;
  return motion_.base_begin + s * (motion_.base_end - motion_.base_begin);
}

void ProbingMachine::StandOverFeet(const ProbingInput& in) {
  motion_.base_begin = BasePoseAt(in.t);
  motion_.base_end = StandingPose(in, in.p_WF);
  motion_.t_base_begin = in.t;
  motion_.t_base_end = in.t + settings_.stop_shift_s;
  ++motion_.revision;
}

Vector6 ProbingMachine::SupportPose(const ProbingInput& in, const Vector3& p_near,
                                    double margin) {
  Vector6 pose = StandingPose(in, in.p_WF);
  const Vector2 com = pose.head<2>() + (YawRotation(pose[3]) * geometry_.p_BCm).head<2>();
  const model::Triangle2 triangle = OtherFeet(in.p_WF, leg_);
  Vector2 target = model::CalcNearestPointWithMargin(triangle, p_near.head<2>(), margin);
  const double factor = settings_.probing.trusted_load_factor;
  if (factor > 0.0 && geometry_.weight_n > 0.0) {
    std::array<double, 3> limits{};
    bool limited = false;
    std::size_t k = 0;
    for (int i = 0; i < kNumLegs; ++i) {
      if (i == leg_) continue;
      limits[k] = factor * trusted_load_[static_cast<std::size_t>(i)];
      limited = limited || std::isfinite(limits[k]);
      ++k;
    }
    if (limited) {
      // Where no point meets every limit, the least overload (beyond 8 times: the margin alone).
      Vector2 shaped;
      const double overload = model::CalcNearestPointWithLeastOverload(
          triangle, p_near.head<2>(), margin, geometry_.weight_n, limits, 8.0, &shaped);
      if (overload > 1.0) {
        ++load_limits_unmet_;
      } else if ((shaped - target).norm() > 1e-6) {
        ++load_limited_moves_;
      }
      target = shaped;
    }
  }
  pose.head<2>() += target - com;
  return pose;
}

Vector3 ProbingMachine::LegUpPoint(int leg) const {
  const Vector6& pose = motion_.base_end;
  return pose.head<3>() +
         RotationOf(pose) * (geometry_.p_BF_nominal[static_cast<std::size_t>(leg)] +
                             Vector3(0.0, 0.0, settings_.probing.leg_up_lift_m));
}

}  // namespace surefoot::probing
