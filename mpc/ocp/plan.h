#pragma once
/// @file
/// The time-varying data of the problem (OCS2's reference manager): mode schedule, touch-down
/// targets and safe regions, base target, probing constraints; and NodeParams, everything a term
/// reads at one node, sampled from the plan (references by the paper's Sec. II-B 3).

#include <array>

#include "config/controller_config.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/mode_schedule.h"
#include "mpc/ocp/swing_trajectory.h"
#include "mpc/ocp/types.h"

namespace surefoot::mpc {

/// A convex safe region for a touch-down: A p_WF + b >= 0, four half-spaces in 3D (paper eq. 6),
/// each from an edge of the VFA polygon and the region's surface normal. A value.
struct FootholdRegion {
  Eigen::Matrix<double, 4, 3> A = Eigen::Matrix<double, 4, 3>::Zero();
  Vector4 b = Vector4::Zero();
};

/// Where and how one swing of the schedule ends. A value.
struct TouchdownTarget {
  Vector3 p_WF = Vector3::Zero();         ///< reference touch-down position, m
  Vector3 normal_W = Vector3::UnitZ();    ///< unit surface normal at the touch-down
  bool has_region = false;                ///< false: the whole plane is allowed (no map, blind)
  FootholdRegion region;
  /// The swing's own shape instead of Plan::swing_shape (the probing walk's short steps, lifts
  /// and holds in the air).
  bool has_swing_shape = false;
  SwingShape swing_shape;
  /// Contact ends this swing at once, wherever it happens (a foot descending to find the ground);
  /// otherwise only near its end (wbc/policy_reference.h).
  bool ends_on_contact = false;
};

/// One force the probing foot must press with on [t_begin, t_end) (an envelope entry). A value.
struct ProbingForceSegment {
  double t_begin = 0.0;
  double t_end = 0.0;
  Vector3 f_W = Vector3::Zero();  ///< N, force on the robot at the probing foot, in W
};

/// The probing state machine's additions (paper Sec. II-C). A value.
struct ProbingSpec {
  static constexpr int kMaxForces = 8;
  int leg = -1;                          ///< probing leg 0..3, or -1 for none
  double support_polygon_begin = 0.0;    ///< support polygon of the other legs enforced on
  double support_polygon_end = 0.0;      ///< [begin, end) (from lift-off until probing is done)
  std::array<ProbingForceSegment, kMaxForces> forces{};
  int num_forces = 0;
  /// The probing foot presses on ground that may give way: while it stands inside the support
  /// polygon window the state estimator must not take it as a fixed support (its displacement
  /// is what collapse detection watches). Read by the rt loop (wbc/policy_reference.h).
  bool probing_leg_untrusted = false;
};

/// Everything time-varying that a term reads at one node. A value.
struct NodeParams {
  double t = 0.0;                                  ///< s
  ContactFlags contact{true, true, true, true};
  StateVector x_ref = StateVector::Zero();
  InputVector u_ref = InputVector::Zero();
  std::array<Vector3, kNumFeet> p_WF_ref{};        ///< foot position references, m
  std::array<Vector3, kNumFeet> v_WF_ref{};        ///< foot velocity references, m/s
  std::array<Vector3, kNumFeet> normal_W{};        ///< surface normal under / below each foot
  std::array<bool, kNumFeet> has_region{};         ///< foot placement constraint present
  std::array<FootholdRegion, kNumFeet> region{};
  int support_polygon_excluded_leg = -1;           ///< >= 0: CoM inside the other three feet
  int probing_force_leg = -1;                      ///< >= 0: that foot tracks f_probe_W
  Vector3 f_probe_W = Vector3::Zero();
};

/// The plan: a value with fixed capacity (copy-assigning one into another does not allocate).
struct Plan {
  ModeSchedule schedule;
  std::array<TouchdownTarget, ModeSchedule::kMaxSwings> touchdowns{};  ///< per swing of schedule
  std::array<Vector3, kNumFeet> p_WF_initial{};          ///< feet before their first swing
  std::array<Vector3, kNumFeet> normal_W_initial{};
  Vector6 base_begin = Vector6::Zero();   ///< base pose (p_WB, ZYX) at t_base_begin
  Vector6 base_end = Vector6::Zero();     ///< base pose at t_base_end (linear in between)
  double t_base_begin = 0.0;
  double t_base_end = 1.0;
  SwingShape swing_shape;
  ProbingSpec probing;

  /// Samples the references at time t: contact flags, base pose by linear interpolation, feet on
  /// their swing splines or footholds, joints by the model's IK (its closest reachable pose where
  /// a target is out of reach), joint velocities from the feet's velocities, forces sharing
  /// the weight equally among the stance feet, zero momentum. Allocation-free.
  void Sample(const CentroidalModel& model, double t, NodeParams* params) const;

  /// Where `leg` stands at t (m, in W): its last touch-down of the schedule at or before t, or
  /// p_WF_initial before its first. For a leg in stance at t.
  Vector3 FindFoothold(int leg, double t) const;
  /// Where swing `sw` of the schedule starts (m, in W): its leg's foothold before the lift-off.
  Vector3 FindSwingStart(int sw) const;
  /// The shape of swing `sw`: its own (TouchdownTarget::has_swing_shape) or swing_shape.
  const SwingShape& SwingShapeOf(int sw) const {
    const TouchdownTarget& td = touchdowns[static_cast<std::size_t>(sw)];
    return td.has_swing_shape ? td.swing_shape : swing_shape;
  }
};

/// What a crawl plan is made of (the probing state machine's PRE_OPT step). A value.
struct CrawlRequest {
  int first_leg = 0;                 ///< the probing leg: it swings first
  int num_swings = 4;                ///< a stride: the probing leg and the three that follow
  double swing_fraction = 0.5;       ///< part of each leg's slot spent swinging (not in GaitConfig)
  Vector3 base_displacement_B = Vector3::Zero();  ///< base target relative to the start, in the
                                                  ///< start heading frame (x forward)
  std::array<TouchdownTarget, ModeSchedule::kMaxSwings> touchdowns{};  ///< used when set below
  bool use_given_touchdowns = false;  ///< false: nominal footholds under the target base pose
};

/// A crawl plan from the current state x0 at time t0: base interpolated from x0's pose to the
/// target over one stride, swings in the crawl order, touch-down targets at the nominal stance of
/// the target pose (forward kinematics at the nominal joints, on the start feet's height).
/// Throws std::invalid_argument for bad gait values (see MakeCrawlSchedule).
Plan MakeCrawlPlan(const CentroidalModel& model, const StateVector& x0, double t0,
                   const config::GaitConfig& gait, const CrawlRequest& request);

/// A plan that stands still at x0's pose with x0's footholds.
Plan MakeStandingPlan(const CentroidalModel& model, const StateVector& x0, double t0);

}  // namespace surefoot::mpc
