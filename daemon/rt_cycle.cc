#include "daemon/rt_cycle.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "wbc/policy_reference.h"

namespace surefoot::daemon {
namespace {

double Seconds(std::chrono::nanoseconds t) { return std::chrono::duration<double>(t).count(); }

void Copy(const model::Vector3& v, std::array<double, 3>* out) { *out = {v.x(), v.y(), v.z()}; }

void CopyProbingStatus(const probing::ProbingStatus& in, ProbingSnapshot* out) {
  out->active = in.active;
  for (std::size_t l = 0; l < out->phase.size(); ++l) {
    out->phase[l] = static_cast<std::uint8_t>(in.phase[l]);
  }
  out->probing_leg = static_cast<std::int8_t>(in.probing_leg);
  out->stop_reason = static_cast<std::uint8_t>(in.stop_reason);
  out->strides = in.strides;
  out->probes = in.probes;
  out->collapses = in.collapses;
  Copy(in.f_probe_W, &out->f_probe_W);
  Copy(in.envelope_min_W, &out->envelope_min_W);
  Copy(in.envelope_max_W, &out->envelope_max_W);
  out->trusted_load_n = in.trusted_load_n;
}

// The estimate as plain numbers, for the other threads and the state segment.
void Snapshot(const estimation::EstimatedState& estimate, EstimateSnapshot* out) {
  out->valid = estimate.valid;
  Copy(estimate.base.X_WB.translation(), &out->p_WB);
  const Eigen::Quaterniond q(estimate.base.X_WB.linear());
  out->quaternion_WB = {q.w(), q.x(), q.y(), q.z()};
  Copy(estimate.base.v_WB, &out->v_WB);
  Copy(estimate.base.w_WB, &out->w_WB);
  Copy(estimate.p_WCm, &out->p_WCm);
  for (std::size_t leg = 0; leg < out->p_WF.size(); ++leg) {
    Copy(estimate.p_WF[leg], &out->p_WF[leg]);
    Copy(estimate.f_WF[leg], &out->f_WF[leg]);
    out->in_contact[leg] = estimate.in_contact[leg];
  }
  Copy(estimate.external.wrench_W.head<3>(), &out->external_force_W);
  Copy(estimate.external.wrench_W.tail<3>(), &out->external_torque_W);
  Copy(estimate.surface_normal_W, &out->surface_normal_W);
  Copy(estimate.surface_point_W, &out->surface_point_W);
}

// Whether the IMU says the trunk is upright enough for the WBC to take it (within ~35 degrees
// of level): the estimator assumes the robot stands on its feet.
bool Upright(const hal::RobotState& measured) {
  if (!measured.imu.valid) return false;
  const auto& q = measured.imu.quaternion_WB;  // (w, x, y, z)
  const double z_z = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);  // R_WB(2, 2)
  return z_z > 0.82;
}

// Throws if `pose` (named `field`) leaves the joint limits of `robot`.
void RequireInsideLimits(const config::RobotConfig& robot, const JointArray& pose,
                         const char* field) {
  for (std::size_t j = 0; j < pose.size(); ++j) {
    const auto& joint = robot.joints[j];
    if (pose[j] >= joint.lower && pose[j] <= joint.upper) continue;
    std::ostringstream message;
    message << field << "[" << j << "] = " << pose[j] << " rad is outside the limits of joint "
            << j << (joint.name.empty() ? "" : " (" + joint.name + ")") << ": [" << joint.lower
            << ", " << joint.upper << "]";
    throw std::invalid_argument(message.str());
  }
}

std::chrono::nanoseconds PositiveSeconds(double seconds, const char* field) {
  if (!(seconds > 0.0 && std::isfinite(seconds))) {
    std::ostringstream message;
    message << field << " = " << seconds << " is out of range: > 0 s";
    throw std::invalid_argument(message.str());
  }
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(seconds));
}

}  // namespace

std::string_view ToString(ControlMode mode) {
  switch (mode) {
    case ControlMode::kDamping: return "damping";
    case ControlMode::kStandingUp: return "standing up";
    case ControlMode::kStanding: return "standing";
    case ControlMode::kSittingDown: return "sitting down";
    case ControlMode::kBalancing: return "balancing";
    case ControlMode::kWalking: return "walking";
  }
  return "unknown";
}

std::string_view ToString(Request request) {
  switch (request) {
    case Request::kNone: return "none";
    case Request::kDamp: return "damp";
    case Request::kStand: return "stand";
    case Request::kSitDown: return "sit down";
    case Request::kBalance: return "balance";
    case Request::kWalk: return "walk";
    case Request::kReturnSafe: return "return safe";
  }
  return "unknown";
}

RtCycle::RtCycle(const config::RobotConfig& robot, const config::ControllerConfig& controller,
                 const DaemonConfig& daemon, const StandTorques& feed_forward)
    : safety_(robot, daemon.safety, controller.stand_up.damping_kd),
      stand_up_(controller.stand_up),
      model_(model::RobotModel::LoadFromFile(robot.urdf)),
      balance_(model_, controller),
      nominal_stance_(robot.nominal_stance),
      sit_pose_(daemon.sit_pose),
      feed_forward_(feed_forward),
      balance_after_stand_up_(daemon.balance_after_stand_up),
      stand_up_duration_(PositiveSeconds(controller.stand_up.duration_s, "stand_up.duration_s")),
      sit_down_duration_(daemon.sit_down_duration),
      mpc_max_age_(daemon.mpc_max_age),
      mpc_first_solution_timeout_(daemon.mpc_first_solution_timeout) {
  track_settings_.probing_force_weight = controller.wbc.probing_force_weight;
  ValidateDaemonConfig(daemon);
  // The nominal stance is checked by LoadRobotConfig; the sit pose is the daemon's own.
  RequireInsideLimits(robot, sit_pose_, "daemon.sit_pose");
}

void RtCycle::Apply(const OperatorIntent& intent, std::chrono::nanoseconds now) {
  const bool up = state_.mode == ControlMode::kStandingUp || state_.mode == ControlMode::kStanding ||
                  state_.mode == ControlMode::kBalancing || state_.mode == ControlMode::kWalking;
  switch (intent.request) {
    case Request::kNone:
      break;
    case Request::kDamp:
      EndWalk(false);
      state_.mode = ControlMode::kDamping;
      break;
    case Request::kStand:
      if (state_.mode == ControlMode::kWalking) {
        state_.walk.stopping = true;  // the plan ends the swing in progress, then UpdateWalk stands
      } else if (!up && stand_up_.StartVia(state_.measured, sit_pose_, nominal_stance_,
                                           stand_up_duration_, now, JointArray{},
                                           feed_forward_.stance)) {
        // From damping: no torque is commanded yet, so the feed-forward ramps in from zero. A
        // robot lying down gets its feet under its hips (the sit pose) first.
        state_.mode = ControlMode::kStandingUp;
      }
      break;
    case Request::kBalance:
      if (state_.mode == ControlMode::kStanding && Upright(state_.measured) &&
          balance_.Start(state_.measured)) {
        state_.mode = ControlMode::kBalancing;
      }
      break;
    case Request::kWalk:
      StartWalk(intent, now);
      break;
    case Request::kReturnSafe:
      if (state_.mode == ControlMode::kWalking && state_.walk.probe) state_.walk.return_safe = true;
      break;
    case Request::kSitDown:
      if (up) {
        EndWalk(false);
        balance_.Disengage();
        state_.mode = stand_up_.Start(state_.measured, sit_pose_, sit_down_duration_, now,
                                      feed_forward_.stance, feed_forward_.sit)
                          ? ControlMode::kSittingDown
                          : ControlMode::kDamping;
      }
      break;
  }
}

void RtCycle::StartWalk(const OperatorIntent& intent, std::chrono::nanoseconds now) {
  if (locomotion_ == nullptr) return;
  if (state_.mode == ControlMode::kStanding) {
    if (!Upright(state_.measured) || !balance_.Start(state_.measured)) return;
    state_.mode = ControlMode::kBalancing;
  }
  if (state_.mode == ControlMode::kBalancing) {
    // A new walk: only solutions planned from its own states are its own (WalkState::walk).
    ++state_.walk.walk;
    walk_started_ = now;
    state_.walk.tracked_solution = 0;
    state_.walk.return_safe = false;
    state_.walk.probing = ProbingSnapshot{};
    state_.mode = ControlMode::kWalking;
  } else if (state_.mode != ControlMode::kWalking || state_.walk.probe != intent.walk_probe) {
    // A walk of the other kind while walking is not a turn: the walkers do not hand over.
    return;
  }
  ++state_.walk.request;
  state_.walk.direction_B = intent.walk_direction_B;
  state_.walk.probe = intent.walk_probe;
  state_.walk.use_map = intent.walk_use_map;
  state_.walk.speed = intent.walk_speed;
  state_.walk.stopping = false;
}

void RtCycle::EndWalk(bool fallback) {
  if (state_.mode != ControlMode::kWalking) return;
  if (fallback) ++state_.walk.fallbacks;
  state_.walk.stopping = false;
  state_.walk.return_safe = false;
  state_.walk.tracked_solution = 0;
  state_.walk.probing.active = false;
  balance_.modes().RequestStand();
  state_.mode = ControlMode::kBalancing;
}

void RtCycle::UpdateWalk(std::chrono::nanoseconds now) {
  const mpc::MpcSolution* solution = locomotion_->FetchSolution();
  if (solution == nullptr || locomotion_->fetched_walk() != state_.walk.walk) {
    // Waiting for the walk's first solution: the WBC keeps standing meanwhile.
    if (now - walk_started_ > mpc_first_solution_timeout_) EndWalk(true);
    return;
  }
  const double t = Seconds(now);
  const bool late = now - std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::duration<double>(solution->t_solved)) >
                    mpc_max_age_;
  if (!mpc::IsUsable(solution->status) || late) {
    EndWalk(true);
    return;
  }
  if (state_.walk.probe) {
    CopyProbingStatus(locomotion_->FetchProbingStatus(), &state_.walk.probing);
    if (solution->finished) {
      EndWalk(false);  // the probing walk has stopped (its foot back on a safe foothold)
      return;
    }
  } else if (state_.walk.stopping && solution->finished) {
    EndWalk(false);  // stopped: the last swing is down and the base over the feet
    return;
  }
  // With the estimate: a swing foot that touches down a little early is put in stance.
  wbc::MakeTrackingReference(locomotion_->centroidal_model(), *solution, t,
                             track_settings_, &balance_.estimate(),
                             &track_reference_);
  wbc::BalanceModes& modes = balance_.modes();
  modes.SetTrackingReference(track_reference_);
  if (modes.mode() != wbc::WbcMode::kTrack) modes.RequestTrack();
  state_.walk.tracked_solution = solution->sequence;
}

const DaemonState& RtCycle::Step(std::chrono::nanoseconds now, const hal::RobotState& measured,
                                 hal::CycleStatus read_status, const OperatorIntent& intent,
                                 std::uint64_t estops, const LoopTiming& timing) {
  ++state_.cycle;
  state_.time = now;
  state_.timing = timing;
  state_.measured = measured;
  state_.read_status = read_status;

  const SafetyRequests requests{estops != seen_estops_, intent.resets != seen_resets_};
  seen_estops_ = estops;
  seen_resets_ = intent.resets;
  // state_.write_status still holds the previous cycle's Write result here.
  const SafetyStatus& safety =
      safety_.Check(state_.measured, state_.read_status, state_.write_status, requests);

  state_.estops_taken = estops;  // a change latched an e-stop in Check above
  if (requests.estop) state_.estop_cycle = state_.cycle;
  // A direct stop before the intent; an intent made before the latest stop (stops_seen below
  // it) is superseded by it and not applied (DaemonState::superseded_intent).
  if (stop_requests_ != state_.stops_taken) {
    state_.stops_taken = stop_requests_;
    state_.stop_cycle = state_.cycle;
    if (state_.mode == ControlMode::kWalking) state_.walk.stopping = true;
  }
  bool new_request = intent.sequence != state_.applied_intent;
  state_.applied_intent = intent.sequence;
  if (new_request && intent.stops_seen < state_.stops_taken) {
    state_.superseded_intent = intent.sequence;
    new_request = false;
  }
  if (safety.damping) {
    EndWalk(false);
    state_.mode = ControlMode::kDamping;  // requests made during a fault are dropped
  } else if (new_request) {
    Apply(intent, now);
  }
  if (state_.mode == ControlMode::kStandingUp && stand_up_.Done(now)) {
    state_.mode = ControlMode::kStanding;
    // The WBC takes over a robot that stands upright (else the joint-space hold goes on).
    if (balance_after_stand_up_ && Upright(state_.measured) && balance_.Start(state_.measured)) {
      state_.mode = ControlMode::kBalancing;
    }
  } else if (state_.mode == ControlMode::kSittingDown && stand_up_.Done(now)) {
    state_.mode = ControlMode::kDamping;
  }

  if (state_.mode == ControlMode::kWalking) UpdateWalk(now);
  const bool wbc = state_.mode == ControlMode::kBalancing || state_.mode == ControlMode::kWalking;
  if (!wbc) balance_.Disengage();
  if (state_.mode == ControlMode::kDamping) {
    state_.command = safety_.damping_command();
  } else if (!wbc || !balance_.Step(state_.measured, &state_.command)) {
    // Standing up, holding, sitting down, or a WBC cycle without a usable measurement.
    stand_up_.Step(now, &state_.command);
  }
  if (wbc) {
    Snapshot(balance_.estimate(), &state_.estimate);
  } else {
    state_.estimate.valid = false;
  }
  state_.command.stamp = now;
  state_.safety = safety_.Filter(&state_.command);
  if (state_.safety.damping) {  // a bad command latched
    EndWalk(false);
    state_.mode = ControlMode::kDamping;
  }
  return state_;
}

const DaemonState& RunHalCycle(hal::Hardware& hardware, hal::RobotState* measured, RtCycle& cycle,
                               std::chrono::nanoseconds now, const OperatorIntent& intent,
                               std::uint64_t estops, const LoopTiming& timing) {
  const hal::CycleStatus read_status = hardware.Read(measured);
  const DaemonState& state = cycle.Step(now, *measured, read_status, intent, estops, timing);
  cycle.RecordWrite(hardware.Write(state.command));
  return state;
}

}  // namespace surefoot::daemon
