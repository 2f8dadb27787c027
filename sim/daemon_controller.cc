#include "sim/daemon_controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>

#include "model/robot_model.h"
#include "model/support_polygon.h"
#include "sim/elevation_map.h"
#include "sim/sim_map_feed.h"

namespace surefoot::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Records a run keeps (reserved at Reset): a 900 s probing walk makes about a thousand reports
// and a few thousand phase changes.
constexpr std::size_t kMaxReports = 16384;
constexpr std::size_t kMaxEvents = 65536;

double Seconds(std::chrono::nanoseconds t) { return std::chrono::duration<double>(t).count(); }

std::string Number(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

std::string Vector(const Eigen::Vector3d& v) {
  return "[" + Number(v.x()) + ", " + Number(v.y()) + ", " + Number(v.z()) + "]";
}

bool Probing(probing::LegPhase phase) {
  return phase == probing::LegPhase::kProbe || phase == probing::LegPhase::kProbeAround;
}

}  // namespace

daemon::WalkRequest WalkRequestOf(WalkVariant variant) {
  daemon::WalkRequest request;
  request.use_map = false;  // blind: the runner feeds the controller no elevation map
  switch (variant) {
    case WalkVariant::kBaseline:
      request.probe = false;  // the MPC-only crawl, as surefootctl walk --no-probe
      return request;
    case WalkVariant::kProbeBlind:
      request.probe = true;  // the paper's probing walk, footholds without a map
      return request;
    case WalkVariant::kProbeMap:
      request.probe = true;  // the probing walk, its footholds adapted on the map (the VFA)
      request.use_map = true;
      return request;
  }
  throw VariantUnavailable(std::string("unavailable: --variant ") + ToString(variant));
}

DaemonController::DaemonController(const model::RobotModel& model,
                                   const config::RobotConfig& robot,
                                   const config::ControllerConfig& controller,
                                   double gravity_mps2, const daemon::DaemonConfig& daemon,
                                   std::optional<ScenarioWalk> walk, bool probe_allowed)
    : robot_(robot),
      controller_(controller),
      daemon_(daemon),
      feed_forward_{daemon::CalcStandingGravityTorques(model, robot.nominal_stance, gravity_mps2),
                    daemon::CalcStandingGravityTorques(model, daemon.sit_pose, gravity_mps2)},
      periods_(daemon::PeriodsOf(controller.loops, daemon)),
      probe_allowed_(probe_allowed),
      walk_(walk) {
  cycle_.emplace(robot_, controller_, daemon_, feed_forward_);  // validates now
  locomotion_.emplace(cycle_->model(), robot_, controller_);
}

void DaemonController::Reset(const hal::RobotState& /*state*/) {
  scheduler_.reset();
  stride_planner_.reset();
  cycle_.emplace(robot_, controller_, daemon_, feed_forward_);
  locomotion_.emplace(cycle_->model(), robot_, controller_);
  stride_planner_.emplace(locomotion_->stride_planning(), locomotion_->centroidal_model(),
                          controller_, maps_.get(), [](std::string_view line) {
                            std::fprintf(stderr, "surefoot-sim: vfa: %.*s\n",
                                         static_cast<int>(line.size()), line.data());
                          });
  cycle_->AttachLocomotion(&*locomotion_);
  sequencer_.emplace(daemon_.stand_on_start, &commands_);
  walk_sent_ = false;
  walk_started_ = false;
  walk_ended_ = false;
  safety_fault_s_ = -1.0;
  safety_fault_ = daemon::Fault::kNone;
  safety_fault_joint_ = -1;
  reports_.clear();
  events_.clear();
  to_times_.clear();
  to_cpu_times_.clear();
  to_iterations_.clear();
  to_cpu_times_.reserve(kMaxReports);
  to_iterations_.reserve(kMaxReports);
  footholds_.clear();
  footholds_.reserve(kMaxReports);
  reports_.reserve(kMaxReports);
  events_.reserve(kMaxEvents);
  to_times_.reserve(kMaxReports);
  dropped_records_ = 0;
  seen_jobs_ = 0;
  probing_s_ = 0.0;
  walking_s_ = 0.0;
  last_t_ = std::chrono::nanoseconds(0);
  // A fixed planning latency keeps runs repeatable bit for bit: one mpc period, the most a solve
  // may take on the robot for 100 Hz to hold; the stride TO's likewise (kStrideToLatency).
  scheduler_.emplace(*cycle_, periods_, &*locomotion_, &*sequencer_, periods_.mpc,
                     &*stride_planner_, kStrideToLatency);
}

void DaemonController::Command(const daemon::ValidatedCommand& command) {
  // As the DDS bridge does: an e-stop is acted on first, as a request to the rt loop (the
  // sequencer takes it as latched already), and queued after.
  if (command.kind == daemon::CommandKind::kEStop && scheduler_) scheduler_->RequestEStop();
  daemon::ValidatedCommand numbered = command;
  numbered.id = ++commands_sent_;
  commands_.Push(numbered);  // in order; a full queue (32 unapplied commands) drops it
}

void DaemonController::Step(std::chrono::nanoseconds t, const hal::RobotState& state,
                            hal::RobotCommand* command) {
  const daemon::ControlMode mode = scheduler_->state().mode;
  if (walk_ && !walk_sent_ && t >= walk_->start &&
      (mode == daemon::ControlMode::kStanding || mode == daemon::ControlMode::kBalancing)) {
    daemon::ValidatedCommand walk;
    walk.kind = daemon::CommandKind::kWalk;
    walk.walk.probe = walk_->probe && probe_allowed_;
    walk.walk.use_map = walk_->use_map;  // a probe-map run's (MakeDaemonController)
    walk.walk.direction_B = walk_->direction_B;
    Command(walk);
    walk_sent_ = true;
  }
  *command = scheduler_->Tick(t, state).command;
  const daemon::ControlMode now = scheduler_->state().mode;
  const daemon::SafetyStatus& safety = scheduler_->state().safety;
  if (safety.damping && safety_fault_s_ < 0.0) {
    safety_fault_s_ = Seconds(t);
    safety_fault_ = safety.reason;
    safety_fault_joint_ = safety.reason_joint;
  }
  if (walk_sent_ && now == daemon::ControlMode::kWalking) walk_started_ = true;
  if (walk_started_ && now != daemon::ControlMode::kWalking) walk_ended_ = true;
  // A probing walk stranded on three legs (no ground at a safe foothold) has stopped too, though
  // it stays in walking mode holding the foot up: nothing more happens without the operator.
  if (walk_started_ && locomotion_->probing_walker().machine().stranded()) walk_ended_ = true;
  DrainRecords(t);
}

ControllerActivity DaemonController::activity() const {
  ControllerActivity a;
  a.walk_ended = walk_ended_;
  return a;
}

void DaemonController::DrainRecords(std::chrono::nanoseconds t) {
  daemon::ProbingRecord record;
  while (locomotion_->records().Pop(&record)) {
    if (record.is_report) {
      if (reports_.size() < reports_.capacity()) {
        reports_.push_back(record.report);
      } else {
        ++dropped_records_;
      }
    } else if (events_.size() < events_.capacity()) {
      events_.push_back(record.event);
    } else {
      ++dropped_records_;
    }
  }
  if (stride_planner_->jobs() != seen_jobs_) {
    seen_jobs_ = stride_planner_->jobs();
    if (to_times_.size() < to_times_.capacity()) {
      to_times_.push_back(stride_planner_->last_job_s());
      to_cpu_times_.push_back(stride_planner_->last_job_cpu_s());
      to_iterations_.push_back(stride_planner_->last_job_iterations());
    }
    // The probing leg's foothold as the VFA left it (the stride's first swing).
    const daemon::FootholdAdapter& vfa = stride_planner_->foothold_adapter();
    if (vfa.stride_swings() > 0 && footholds_.size() < footholds_.capacity()) {
      const terrain::FootholdAdaptation& a = vfa.stride_adaptation(0);
      footholds_.push_back({Seconds(t), a.leg, a.status, a.p_ref_W, a.p_W, a.has_region});
    }
  }
  const daemon::WalkState& walk = scheduler_->state().walk;
  const double dt = last_t_.count() > 0 ? Seconds(t - last_t_) : 0.0;
  last_t_ = t;
  if (scheduler_->state().mode == daemon::ControlMode::kWalking && walk.probe) {
    walking_s_ += dt;
    bool probing = false;
    for (std::uint8_t p : walk.probing.phase) probing = probing || Probing(static_cast<probing::LegPhase>(p));
    if (probing) probing_s_ += dt;
  }
}

std::vector<std::string> DaemonController::TelemetryColumnNames() const {
  std::vector<std::string> names;
  for (int leg = 0; leg < model::kNumLegs; ++leg) names.push_back("ctl_phase_" + std::string(model::LegName(leg)));
  names.push_back("ctl_probing_leg");
  for (const char* axis : {"x", "y", "z"}) names.push_back(std::string("ctl_f_probe_") + axis);
  for (const char* axis : {"x", "y", "z"}) names.push_back(std::string("ctl_f_mpc_") + axis);
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    for (const char* axis : {"x", "y", "z"}) {
      names.push_back("ctl_f_est_" + std::string(model::LegName(leg)) + "_" + axis);
    }
  }
  for (const char* axis : {"x", "y", "z"}) names.push_back(std::string("ctl_env_min_") + axis);
  for (const char* axis : {"x", "y", "z"}) names.push_back(std::string("ctl_env_max_") + axis);
  names.push_back("ctl_com_x");
  names.push_back("ctl_com_y");
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    for (const char* axis : {"x", "y", "z"}) {
      names.push_back("ctl_foot_" + std::string(model::LegName(leg)) + "_" + axis);
    }
  }
  names.push_back("ctl_sp_margin");
  for (int leg = 0; leg < model::kNumLegs; ++leg) names.push_back("ctl_trust_" + std::string(model::LegName(leg)));
  return names;
}

void DaemonController::CalcTelemetry(double* values) const {
  const daemon::DaemonState& state = scheduler_->state();
  const daemon::ProbingSnapshot& probing = state.walk.probing;
  const bool probing_walk = state.mode == daemon::ControlMode::kWalking && state.walk.probe;
  const bool estimate = state.estimate.valid;
  int k = 0;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    values[k++] = probing_walk ? probing.phase[static_cast<std::size_t>(leg)] : -1.0;
  }
  const int leg = probing_walk ? probing.probing_leg : -1;
  values[k++] = leg;
  for (int i = 0; i < 3; ++i) values[k++] = probing_walk ? probing.f_probe_W[static_cast<std::size_t>(i)] : kNaN;
  // The MPC's force of the probing foot as the WBC took it this cycle (its QP's bias).
  const wbc::WbcReference& reference = cycle_->balance().modes().reference();
  for (int i = 0; i < 3; ++i) {
    values[k++] = leg >= 0 ? reference.f_WF[static_cast<std::size_t>(leg)][i] : kNaN;
  }
  for (int l = 0; l < model::kNumLegs; ++l) {
    for (int i = 0; i < 3; ++i) {
      values[k++] = estimate ? state.estimate.f_WF[static_cast<std::size_t>(l)][static_cast<std::size_t>(i)] : kNaN;
    }
  }
  for (int i = 0; i < 3; ++i) values[k++] = probing_walk ? probing.envelope_min_W[static_cast<std::size_t>(i)] : kNaN;
  for (int i = 0; i < 3; ++i) values[k++] = probing_walk ? probing.envelope_max_W[static_cast<std::size_t>(i)] : kNaN;
  values[k++] = estimate ? state.estimate.p_WCm[0] : kNaN;
  values[k++] = estimate ? state.estimate.p_WCm[1] : kNaN;
  for (int l = 0; l < model::kNumLegs; ++l) {
    for (int i = 0; i < 3; ++i) {
      values[k++] = estimate ? state.estimate.p_WF[static_cast<std::size_t>(l)][static_cast<std::size_t>(i)] : kNaN;
    }
  }
  double margin = kNaN;
  if (estimate && leg >= 0) {
    model::Triangle2 tri;
    std::size_t c = 0;
    for (int l = 0; l < model::kNumLegs; ++l) {
      if (l == leg) continue;
      const auto& p = state.estimate.p_WF[static_cast<std::size_t>(l)];
      tri[c++] = Eigen::Vector2d(p[0], p[1]);
    }
    margin = model::CalcSupportMargin(tri, Eigen::Vector2d(state.estimate.p_WCm[0], state.estimate.p_WCm[1]));
  }
  values[k++] = margin;
  for (int l = 0; l < model::kNumLegs; ++l) {
    values[k++] = probing_walk ? probing.trusted_load_n[static_cast<std::size_t>(l)] : kNaN;
  }
}

std::string DaemonController::MetricsJson() const {
  const probing::ProbingWalker& walker = locomotion_->probing_walker();
  const probing::ProbingMachine& machine = walker.machine();
  const probing::ProbingStatus& status = machine.status();
  std::uint64_t collapses = 0;
  for (const probing::ProbeReport& r : reports_) collapses += r.verdict == probing::ProbeVerdict::kCollapsed ? 1 : 0;
  auto median_of = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? kNaN : v[v.size() / 2];
  };
  auto max_of = [](const std::vector<double>& v) {
    return v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
  };
  // A solve whose CPU time exceeded the latency the simulation gave it would have been late on
  // this machine even unloaded (wall-clock time also counts what other processes took).
  std::uint64_t overruns = 0;
  for (double s : to_cpu_times_) overruns += s > Seconds(kStrideToLatency) ? 1 : 0;
  std::vector<double> iterations(to_iterations_.begin(), to_iterations_.end());
  const char* walk = !walk_ ? "none" : (walk_->probe && probe_allowed_ ? "probing" : "baseline");
  std::ostringstream json;
  json << "\"probing\": {\n";
  json << "    \"walk\": \"" << walk << "\",\n";
  json << "    \"probes\": " << reports_.size() << ",\n";
  json << "    \"collapses_detected\": " << collapses << ",\n";
  json << "    \"alternatives_used\": " << machine.alternatives_used() << ",\n";
  json << "    \"probe_around_failures\": " << machine.probe_around_failures() << ",\n";
  json << "    \"return_safe\": " << machine.return_safe_count() << ",\n";
  json << "    \"stance_retakes\": " << machine.stance_retakes() << ",\n";
  json << "    \"load_limited_moves\": " << machine.load_limited_moves() << ",\n";
  json << "    \"load_limits_unmet\": " << machine.load_limits_unmet() << ",\n";
  json << "    \"strides\": " << status.strides << ",\n";
  json << "    \"stop_reason\": \"" << probing::ToString(status.stop_reason) << "\",\n";
  json << "    \"probing_time_s\": " << Number(probing_s_) << ",\n";
  json << "    \"walking_time_s\": " << Number(walking_s_) << ",\n";
  json << "    \"probing_time_share\": " << Number(walking_s_ > 0.0 ? probing_s_ / walking_s_ : 0.0) << ",\n";
  json << "    \"records_dropped\": " << dropped_records_ + locomotion_->records_dropped() << ",\n";
  json << "    \"stride_to\": {\"solves\": " << to_times_.size() << ", \"latency_s\": "
       << Number(Seconds(kStrideToLatency)) << ", \"cpu_median_s\": " << Number(median_of(to_cpu_times_))
       << ", \"cpu_max_s\": " << Number(max_of(to_cpu_times_)) << ", \"wall_median_s\": "
       << Number(median_of(to_times_)) << ", \"wall_max_s\": " << Number(max_of(to_times_))
       << ", \"median_iterations\": " << Number(median_of(iterations)) << ", \"max_iterations\": "
       << Number(max_of(iterations)) << ", \"cpu_overruns\": " << overruns << "},\n";
  // The VFA (terrain/vfa.h) on the planner thread: each stride's adaptations by status, and the
  // probing leg's foothold of each request (the reference and where the VFA moved it).
  const daemon::FootholdAdapter& vfa = stride_planner_->foothold_adapter();
  json << "    \"vfa\": {\"use_map\": " << (walk_ && walk_->use_map ? "true" : "false")
       << ", \"maps_published\": " << maps_->published() << ", \"adaptations\": {";
  for (std::size_t k = 0; k < vfa.counts().size(); ++k) {
    json << (k ? ", " : "") << "\""
         << terrain::ToString(static_cast<terrain::AdaptStatus>(k)) << "\": " << vfa.counts()[k];
  }
  json << "}, \"footholds\": [";
  for (std::size_t i = 0; i < footholds_.size(); ++i) {
    const FootholdRecord& f = footholds_[i];
    json << (i ? ",\n      " : "\n      ") << "{\"t_s\": " << Number(f.t_s)
         << ", \"leg\": " << f.leg << ", \"status\": \"" << terrain::ToString(f.status)
         << "\", \"p_ref_W\": " << Vector(f.p_ref_W) << ", \"p_W\": " << Vector(f.p_W)
         << ", \"has_region\": " << (f.has_region ? "true" : "false") << "}";
  }
  json << (footholds_.empty() ? "]},\n" : "\n    ]},\n");
  json << "    \"log\": [";
  for (std::size_t i = 0; i < reports_.size(); ++i) {
    const probing::ProbeReport& r = reports_[i];
    static constexpr const char* kPoints[] = {"centre", "front", "back", "left", "right"};
    const char* point = r.point >= 0 && r.point < 5 ? kPoints[r.point] : "around";
    json << (i ? ",\n      " : "\n      ") << "{\"t_s\": " << Number(r.t_s) << ", \"leg\": " << r.leg
         << ", \"stride\": " << r.stride << ", \"attempt\": " << r.attempt << ", \"point\": \""
         << point << "\", \"p_target_WF\": " << Vector(r.p_target_WF) << ", \"p_WF\": " << Vector(r.p_WF)
         << ", \"envelope_W\": [";
    for (std::size_t f = 0; f < r.envelope_W.size(); ++f) json << (f ? ", " : "") << Vector(r.envelope_W[f]);
    json << "], \"applied_W\": [";
    for (std::size_t f = 0; f < r.applied_W.size(); ++f) json << (f ? ", " : "") << Vector(r.applied_W[f]);
    json << "], \"forces_applied\": " << r.forces_applied << ", \"displacement_m\": "
         << Number(r.displacement_m) << ", \"verdict\": \"" << probing::ToString(r.verdict) << "\"}";
  }
  json << (reports_.empty() ? "]\n" : "\n    ]\n");
  json << "  },\n";
  // What ended a walk that the rt loop left for the damping mode: the supervisor's first fault.
  json << "  \"safety_fault\": ";
  if (safety_fault_s_ < 0.0) {
    json << "null";
  } else {
    const bool joint = safety_fault_joint_ >= 0 && safety_fault_joint_ < hal::kNumJoints;
    json << "{\"time_s\": " << Number(safety_fault_s_) << ", \"fault\": \""
         << daemon::ToString(safety_fault_) << "\", \"joint\": "
         << (joint ? "\"" + robot_.joints[static_cast<std::size_t>(safety_fault_joint_)].name + "\""
                   : std::string("null"))
         << "}";
  }
  return json.str();
}

void DaemonController::ObserveElevationMap(const HeightGrid& grid, const Eigen::Isometry3d& X_SimB,
                                           double noise_stddev) {
  if (!scheduler_) return;
  const daemon::EstimateSnapshot& estimate = scheduler_->state().estimate;
  if (!estimate.valid) return;  // no odometry to register the map with yet
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(estimate.p_WB[0], estimate.p_WB[1], estimate.p_WB[2]);
  const auto& q = estimate.quaternion_WB;
  X_WB.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  ToControllerMap(grid, X_SimB, X_WB, noise_stddev, controller_.terrain.map.frame, ++maps_made_,
                  &maps_->BeginWrite());
  maps_->Publish();
}

std::unique_ptr<Controller> MakeDaemonController(const ControllerContext& context) {
  std::optional<ScenarioWalk> walk = context.scenario.walk;
  if (walk) {
    // (Throws VariantUnavailable for a variant this build cannot run.)
    const daemon::WalkRequest request = WalkRequestOf(context.variant);
    walk->probe = request.probe;
    walk->use_map = request.use_map;
  }
  return std::make_unique<DaemonController>(context.model, context.robot, context.controller,
                                            context.gravity_mps2, daemon::DaemonConfig{},
                                            walk, /*probe_allowed=*/true);
}

}  // namespace surefoot::sim
