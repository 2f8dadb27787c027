#pragma once
/// @file
/// The stepping-probing state machine of the paper (Sec. II-D, Fig. 4), as plain data and a step
/// function that a scheduler calls (the mpc loop, 100 Hz): no threads, clocks or solvers inside.
///
/// The legs take turns in the crawl's order (mpc::CrawlLegOrder). One turn of leg L:
///   PRE_OPT        the stride's target base pose target_distance_m ahead in the walk direction
///                  (fixed for the four turns of a stride, so that each foot steps that far per
///                  stride), its height, roll and pitch on the local surface plane; the reference
///                  footholds at the nominal stance under it.
///   SEND           a StrideRequest for the TO (L first, then the three after it); the machine
///                  does not wait for it: the planner thread answers, on a map-aided walk after
///                  adapting the references with the VFA (probing/stride_planner.h).
///   OPT            holds the stance until the response arrives (planning_timeout_s at most). Out
///                  come the probing foothold (the TO's touch-down of L; the VFA's foothold where
///                  the TO's left L's safe region) and L's GRF envelope; on
///                  the first attempt the alternatives are laid alternative_spacing_m apart ahead
///                  of the probing point.
///   MOVE           the base into the support triangle of the other three feet (support_margin_m
///                  inside, over shift_duration_s, the MPC's support-polygon constraint active
///                  from then until L's turn ends); once the estimated CoM is at least
///                  mpc.support_polygon_margin_m inside, L lifts off.
///   DETECT_CONTACT the swing aims press_depth_m below the foothold and goes on descending
///                  (descend_speed_mps, up to descend_depth_m below it). Contact (the estimator's
///                  debounced flag: contact_samples successive samples over the threshold) starts
///                  the probe where it happened, early or late; so does a foot still resting
///                  blocked_contact_m above the descent's deepest point once the descent has
///                  ended and dwelt (no_contact_dwell_s): it stands on something, though its
///                  push stayed under the threshold. Reaching max_leg_extension_m, or that dwell
///                  at the deepest point, without contact is a "no contact" verdict.
///   PROBE          each envelope force for envelope_hold_s, in increasing normal force, after
///                  settle_s; the foot's estimated position is watched: moving more than
///                  collapse_displacement_m from the contact is a collapse.
///   PROBE_AROUND   the same at probe_around_points points probe_around_radius_m around the
///                  foothold (front, back, left, right for four), then back onto the foothold.
///                  The foothold is safe only if every point held; it becomes L's latest safe
///                  foothold and the next leg's turn begins.
///   LEG_UP         a collapse or no contact: the foot goes to a fixed point below the hip
///                  (leg_up_lift_m above its nominal stance point) and is held there while the
///                  next alternative is planned (SEND, OPT, MOVE again).
///   RETURN_SAFE    every alternative failed: the foot goes back to L's latest safe foothold and
///                  the walk stops until the operator gives a new direction. Should the foot
///                  find no ground there either (the foothold has gone since), it is held up on
///                  three legs and the walk stops (StopReason::kSafeFootholdGone, stranded()).
/// An operator's stop (or return-safe) while a foot is off its latest safe foothold sends it back
/// there (RETURN_SAFE) before the walk stops. A stance foot that moves more than the collapse
/// threshold during another leg's turn (its foothold held the probe but not the load that came
/// later) ends the walk safely too: the probing foot goes back to its latest safe foothold, then
/// the base moves into the triangle of the other three and the foot that sank goes back to its
/// previous safe foothold (RETURN_SAFE of that leg). If the probing foot was pressing (on the
/// ground, the foothold holding so far) it stays down as a support instead, the press released:
/// the foot that sank goes back first, then the probing foot to its latest safe foothold, each
/// after the base has moved into the triangle of the other three. Then that leg takes its turn again (up to
/// stance_collapse_retakes times per leg and stride; the retake starts at the alternative after the
/// one that gave way, not at footholds of that turn that already failed) and the walk goes on
/// with the turn it interrupted, or, past that count (or with no alternative left), the walk stops.
///
/// The machine's output is a MotionPlan (what the MPC is to do, which probing::ProbingWalker
/// renders into the MPC's plan), the StrideRequest it posts, and its reports and events.

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "config/controller_config.h"
#include "mpc/ocp/plan.h"
#include "mpc/ocp/swing_trajectory.h"
#include "mpc/to/grf_envelope.h"
#include "probing/probing_types.h"
#include "probing/stride_planner.h"

namespace surefoot::probing {

using Vector2 = Eigen::Vector2d;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// Every figure the machine uses: a value (from config/controller.yaml; see FromConfig).
struct ProbingSettings {
  config::ProbingConfig probing;
  config::GaitConfig gait;
  double min_support_margin_m = 0.02;  ///< mpc.support_polygon_margin_m
  /// How long before the lift-off the support-polygon constraint starts, s (the crawl's lead).
  double support_polygon_lead_s = 0.2;
  /// A stance foot (not the probing one) moving this far during a turn, relative to the other
  /// stance feet (less their mean displacement), is a collapse under it.
  double stance_collapse_m = 0.03;
  /// Contact counts only after the foot rose this far above its lift-off point (m), or covered
  /// contact_after_fraction of its way in that share of the swing's time.
  double airborne_clearance_m = 0.01;
  double contact_after_fraction = 0.5;
  /// Time allowed for the base to reach the support triangle after its move ends, s.
  double support_timeout_s = 2.0;
  /// Time the foot may rest at the deepest point without contact before "no contact", s.
  double no_contact_dwell_s = 0.3;
  /// The base's move to the four-leg standing pose when the walk stops, s.
  double stop_shift_s = 1.0;
};
/// The settings from the controller configuration. Throws std::invalid_argument naming the field
/// for a value outside its range (those that config/config_loader.cc does not check already).
ProbingSettings MakeProbingSettings(const config::ControllerConfig& config);

/// The robot's figures the machine needs: a value.
struct ProbingGeometry {
  std::array<Vector3, kNumLegs> p_BF_nominal{};  ///< feet at the nominal stance, in B, m
  Vector3 p_BCm = Vector3::Zero();               ///< nominal CoM in B, m
  double foot_radius = 0.0;                      ///< m (foot centres lie this far above ground)
  double weight_n = 0.0;                         ///< m g, N (0: no stance load limits)
};

/// What the machine reads each step: a value, all in W from the rt loop's latest estimate.
struct ProbingInput {
  double t = 0.0;                                 ///< s, the controller's clock
  std::array<Vector3, kNumLegs> p_WF{};           ///< estimated feet (centres), m
  std::array<Vector3, kNumLegs> f_WF{};           ///< estimated contact forces on the robot, N
  std::array<bool, kNumLegs> in_contact{};        ///< debounced contact
  std::array<double, kNumLegs> extension_m{};     ///< hip(thigh joint)-to-foot distance, m
  Vector6 base_pose = Vector6::Zero();            ///< (p_WB, yaw, pitch, roll)
  Vector3 p_WCm = Vector3::Zero();                ///< centre of mass, m
  Vector3 normal_W = Vector3::UnitZ();            ///< local surface normal (plane fit)
  Vector3 plane_point_W = Vector3::Zero();        ///< a point of that plane (foot centres)
};

/// One stretch of the moving leg's path in the air, from p_begin at t_begin to p_end at t_end
/// (swing splines of `shape`). A value.
struct AirSegment {
  double t_begin = 0.0;
  double t_end = 0.0;
  Vector3 p_begin = Vector3::Zero();
  Vector3 p_end = Vector3::Zero();
  mpc::SwingShape shape;
  /// Contact ends this stretch at once (a descent looking for the ground); otherwise contact
  /// counts only near its end, as for any swing (wbc::TrackingReferenceSettings).
  bool ends_on_contact = false;
  /// The safe region of the foothold this stretch goes to (the VFA's, as the stride TO's
  /// response gave it: the way to the probing foothold on a map-aided walk), for the MPC's
  /// foot-placement constraint after its touch-down; false: the whole plane.
  bool has_region = false;
  mpc::FootholdRegion region;
};

/// What the MPC is to do now: a value that the walker renders into mpc::Plan.
struct MotionPlan {
  static constexpr int kMaxAirSegments = 3;
  /// Base pose (p_WB, yaw, pitch, roll): linear from base_begin at t_base_begin to base_end at
  /// t_base_end, held outside.
  Vector6 base_begin = Vector6::Zero();
  Vector6 base_end = Vector6::Zero();
  double t_base_begin = 0.0;
  double t_base_end = 0.0;
  /// The leg in the air (its segments, contiguous; the last one ends far ahead, so the foot is
  /// held at its end point until the machine says otherwise), or -1. Every other leg stands.
  int air_leg = -1;
  std::array<AirSegment, kMaxAirSegments> air{};
  int num_air = 0;
  /// Support polygon of the legs other than support_leg on [sp_begin, sp_end) (-1: none).
  int support_leg = -1;
  double sp_begin = 0.0;
  double sp_end = 0.0;
  /// The probing foot's forces (leg support_leg, in stance), and whether the estimator must not
  /// take that foot as a fixed support meanwhile.
  std::array<mpc::ProbingForceSegment, kNumEnvelopeForces> forces{};
  int num_forces = 0;
  bool probing_leg_untrusted = false;
  std::uint64_t revision = 0;  ///< +1 at every change
};

/// The machine: a value (copies are independent machines). Allocation-free after construction.
class ProbingMachine {
 public:
  static constexpr int kMaxEvents = 32;    ///< per step; further events are counted as dropped
  static constexpr int kMaxReports = 8;

  ProbingMachine(const ProbingSettings& settings, const ProbingGeometry& geometry);

  /// Starts a walk at in.t in `direction_B` (base heading frame, x forward; normalised; a zero
  /// vector steps in place), from the stance of `in`, whose footholds become the latest safe ones.
  void Start(const ProbingInput& in, const Vector2& direction_B);
  /// A new direction for the strides planned from now on (non-finite: ignored).
  void SetDirection(const Vector2& direction_B);
  /// Stop (or, with `return_safe`, the operator's return-safe): takes effect at the next Step.
  void RequestStop(bool return_safe);
  /// Ends the walk at once, without a motion of its own (the rt loop has left walking: an
  /// e-stop, a fault or a late MPC; the WBC holds the robot).
  void Abort(double t);
  /// One step at in.t (non-decreasing). `response` is the planner's latest, or null; a response
  /// to an earlier request is ignored.
  void Step(const ProbingInput& in, const StrideResponse* response);

  /// The request SEND posted last (id 0: none yet). The caller sends it once per id.
  const StrideRequest& request() const { return request_; }
  const MotionPlan& motion() const { return motion_; }
  const ProbingStatus& status() const { return status_; }
  /// True from Start until the walk has stopped (and the base's stop move has ended).
  bool walking() const { return walking_; }
  bool stopping() const { return stop_reason_ != StopReason::kNone; }
  /// The walk has stopped with a foot held up: RETURN_SAFE found no ground at the latest safe
  /// foothold (StopReason::kSafeFootholdGone). The machine holds the robot on three legs
  /// until the walk is aborted (e-stop, damp) or the operator takes over; nothing more
  /// happens by itself.
  bool stranded() const { return walking_ && stop_reason_ == StopReason::kSafeFootholdGone; }
  LegPhase phase(int leg) const { return status_.phase[static_cast<std::size_t>(leg)]; }
  const std::array<Vector3, kNumLegs>& safe_footholds() const { return p_safe_; }
  const mpc::GrfEnvelope& envelope() const { return response_.result.envelope; }

  /// Reports and events of the last Step (cleared by each Step).
  int num_reports() const { return num_reports_; }
  const ProbeReport& report(int i) const { return reports_[static_cast<std::size_t>(i)]; }
  int num_events() const { return num_events_; }
  const Event& event(int i) const { return events_[static_cast<std::size_t>(i)]; }
  std::uint64_t dropped_events() const { return dropped_events_; }

  /// Totals since construction, for metrics.
  std::uint64_t alternatives_used() const { return alternatives_used_; }
  std::uint64_t probe_around_failures() const { return probe_around_failures_; }
  std::uint64_t return_safe_count() const { return return_safe_count_; }
  /// Turns taken again after a stance foothold gave way.
  std::uint64_t stance_retakes() const { return stance_retakes_; }
  /// Moves into a support triangle that the stance feet's trusted loads shaped, and those where
  /// no point of the triangle met them all (the move then aimed for the least overload).
  std::uint64_t load_limited_moves() const { return load_limited_moves_; }
  std::uint64_t load_limits_unmet() const { return load_limits_unmet_; }
  /// The largest normal force each foot held when it was probed at its latest safe foothold, N
  /// (+inf for the footholds the walk started on).
  const std::array<double, kNumLegs>& trusted_loads() const { return trusted_load_; }

 private:
  enum class Sub : std::uint8_t { kNone, kShift, kAir, kPress, kLift };

  void Enter(int leg, LegPhase phase, double t);
  void Emit(const Event& event);
  void BeginTurn(const ProbingInput& in);
  void PreOpt(const ProbingInput& in);
  void Send(const ProbingInput& in);
  void TakeResponse(const ProbingInput& in, const StrideResponse* response);
  void StartMove(const ProbingInput& in);
  void LiftOff(const ProbingInput& in, const Vector3& p_target, LegPhase phase);
  void UpdateAir(const ProbingInput& in);
  void StartPress(const ProbingInput& in);
  void UpdatePress(const ProbingInput& in);
  void PointDone(const ProbingInput& in);
  void FootholdFailed(const ProbingInput& in, ProbeVerdict verdict);
  void StartLegUp(const ProbingInput& in);
  void StartReturnSafe(const ProbingInput& in, StopReason reason);
  void LegDone(const ProbingInput& in, const Vector3& p_foothold);
  void Finish(const ProbingInput& in, StopReason reason);
  void HandleStopRequest(const ProbingInput& in);
  void CheckStanceCollapse(const ProbingInput& in);
  /// How far stance foot `i` moved since the turn began, relative to the other stance feet, m.
  double StanceFootMotion(const std::array<Vector3, kNumLegs>& p_WF, int i) const;
  void ShiftThenReturn(const ProbingInput& in, const Vector3& p_target);
  void StartInterruptedReturn(const ProbingInput& in);
  void StartRecovery(const ProbingInput& in);
  /// The leg that gave way is back on its previous safe foothold: it takes its turn again, then
  /// the interrupted turn follows.
  void ResumeAfterRecovery(const ProbingInput& in);
  bool ReadyToLift(const ProbingInput& in) const;
  void Report(const ProbingInput& in, ProbeVerdict verdict);
  /// The largest normal force (along normal_W) of the press's completed holds, 0 if none.
  double LargestHeldNormal(const Vector3& normal_W) const;
  void ClearProbing();

  // Geometry helpers.
  Vector6 StandingPose(const ProbingInput& in, const std::array<Vector3, kNumLegs>& feet) const;
  Vector3 OnPlane(const ProbingInput& in, const Vector3& p) const;
  Vector3 WalkDirectionW(double yaw) const;
  Vector3 LegUpPoint(int leg) const;
  /// The base reference now.
  Vector6 BasePoseAt(double t) const;
  /// The standing pose over the current feet moved so that the CoM lies `margin` inside the
  /// other legs' triangle (those of leg_'s turn), at its point nearest p_near, and where no
  /// stance foot carries more than trusted_load_factor times what it held when probed (a leg is
  /// about to lift or to press: either way the other three may have to carry the robot alone);
  /// where no point at the margin meets every limit, the point that overloads the feet least.
  Vector6 SupportPose(const ProbingInput& in, const Vector3& p_near, double margin);
  /// The base moves over the four feet to the standing pose, over stop_shift_s.
  void StandOverFeet(const ProbingInput& in);
  void SetAirPath(double t, const Vector3& p_from, const Vector3& p_target, double duration,
                  const mpc::SwingShape& shape, const Vector3& normal);
  void HoldAt(double t, const Vector3& p);

  ProbingSettings settings_;
  ProbingGeometry geometry_;

  bool walking_ = false;
  StopReason stop_reason_ = StopReason::kNone;
  bool stop_requested_ = false;
  bool return_safe_requested_ = false;
  bool finishing_ = false;  // the base's stop move is under way
  Vector2 direction_B_ = Vector2::UnitX();
  double heading_ = 0.0;  // yaw of the walk (the base's at Start), rad
  std::array<int, kNumLegs> order_{};
  int order_index_ = 0;
  int turns_in_stride_ = 0;

  int leg_ = -1;  // the leg whose turn it is
  Sub sub_ = Sub::kNone;
  int attempt_ = 0;
  int point_ = 0;  // 0 the foothold; 1..N around it; N + 1 back onto it
  double t_sub_ = 0.0;       // start of the current sub-step
  double t_liftoff_ = 0.0;
  Vector3 p_liftoff_ = Vector3::Zero();
  double t_deepest_ = 0.0;   // when the descent reaches its deepest point
  Vector3 p_deepest_ = Vector3::Zero();  // ... and that point
  bool airborne_ = false;  // the foot rose clear of its lift-off point
  Vector6 stride_target_ = Vector6::Zero();
  std::array<Vector3, kNumLegs> p_ref_{};       // reference footholds of the stride
  std::array<Vector3, kNumLegs> p_safe_{};      // latest safe footholds
  std::array<Vector3, kNumLegs> p_safe_prev_{};  // the ones before them
  // The largest normal force each foot held at its latest safe foothold when it was probed there
  // (+inf for the footholds the walk started on), and the same for p_safe_prev_, N.
  std::array<double, kNumLegs> trusted_load_{};
  std::array<double, kNumLegs> trusted_load_prev_{};
  double probed_load_ = 0.0;  // this turn's foothold: the largest normal force it held, N
  int collapsed_leg_ = -1;  // a stance foothold gave way: that leg goes back to p_safe_prev_
  // A pressing leg kept down as a support while the collapsed leg goes back; it returns to its
  // own safe foothold after (returning_interrupted_ while it does).
  int interrupted_leg_ = -1;
  bool returning_interrupted_ = false;
  double interrupted_trust_ = 0.0;  // its trusted load at its safe foothold
  bool retake_ = false;     // this turn is a retake after a stance collapse
  // Which attempt of its turn gave each leg its latest safe foothold (0: the TO's foothold, k:
  // the k-th alternative), and where a retake of that leg starts: after the attempt whose
  // foothold gave way (-1: no retake pending). The footholds before it failed their probe or gave
  // way under a later load; probed again they would hold once more and fail the same way.
  // Only for a foothold taken for the current stride target (safe_target_id_, stride_target_id_
  // counts PRE_OPT's new targets): a foothold from the stride before is retaken at the new
  // target's own footholds.
  std::array<int, kNumLegs> safe_attempt_{};
  std::array<int, kNumLegs> retake_attempt_{};
  std::array<std::uint64_t, kNumLegs> safe_target_id_{};
  std::uint64_t stride_target_id_ = 0;
  int resume_index_ = 0;    // order_index_ of the turn the stance collapse interrupted
  std::array<int, kNumLegs> retakes_in_stride_{};
  std::array<Vector3, kNumLegs> p_turn_start_{};  // feet when the turn began (stance collapse)
  std::array<Vector3, 10> alternatives_{};
  int num_alternatives_ = 0;
  Vector3 p_probe_ = Vector3::Zero();    // the foothold of this attempt
  Vector3 p_target_ = Vector3::Zero();   // where the foot was sent now
  Vector3 p_contact_ = Vector3::Zero();  // where it touched down
  Vector3 p_foothold_contact_ = Vector3::Zero();  // contact at the foothold itself (point 0)
  double t_request_ = 0.0;
  StrideRequest request_;
  StrideResponse response_;  // the one this turn uses
  mpc::ProbingSequence sequence_;
  int holds_done_ = 0;
  double max_displacement_ = 0.0;
  std::array<Vector3, kNumEnvelopeForces> applied_{};
  // The hold in progress: the estimated force summed over its second half (UpdatePress).
  Vector3 hold_force_sum_ = Vector3::Zero();
  int hold_samples_ = 0;

  MotionPlan motion_;
  ProbingStatus status_;
  std::array<ProbeReport, kMaxReports> reports_{};
  int num_reports_ = 0;
  std::array<Event, kMaxEvents> events_{};
  int num_events_ = 0;
  std::uint64_t dropped_events_ = 0;
  std::uint64_t alternatives_used_ = 0;
  std::uint64_t probe_around_failures_ = 0;
  std::uint64_t return_safe_count_ = 0;
  std::uint64_t stance_retakes_ = 0;
  std::uint64_t load_limited_moves_ = 0;
  std::uint64_t load_limits_unmet_ = 0;
};

}  // namespace surefoot::probing
