#pragma once
/// @file
/// The crawl in the MPC (paper Sec. II-B 3, II-C): a rolling plan of crawl strides (one leg at a
/// time, stride GaitConfig::stride_duration_s, the base moving GaitConfig::target_distance_m per
/// stride) kept ahead of the SQP's horizon, and one real-time SQP iteration per call.
///
/// Each leg's slot (a quarter stride) starts with a four-leg stance in which the base reference
/// makes the smallest shift (from its linear progress along the stride) that puts the CoM
/// CrawlWalkerSettings::com_margin_m inside the support triangle of the three other feet, then
/// the leg swings while the base holds there. The support-polygon constraint of the problem
/// (ProbingSpec) is set on the leg that swings next, from support_polygon_lead_s before its
/// lift-off to its touch-down; with the paper's barrier (mu 100) it dominates the base tracking
/// there and holds the CoM near the triangle's middle. Stance feet are referenced where the
/// state x0 puts them (so the MPC's stance references follow where the feet really landed);
/// touch-down targets are the nominal footholds under each stride's target base pose.

#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "config/controller_config.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/plan.h"
#include "mpc/ocp/problem.h"
#include "mpc/sqp/policy.h"
#include "mpc/sqp/sqp_solver.h"

namespace surefoot::mpc {

/// One MPC result for the WBC: a value. Copy-assigning one into another of the same size (as
/// every solution of one CrawlWalker is) allocates nothing, so it can go through a triple buffer.
struct MpcSolution {
  Plan plan;             ///< the plan the solve used (schedule, swing splines, footholds)
  Policy policy;         ///< optimised states and inputs over the horizon
  double t_solved = 0;   ///< the solve's initial time, s
  SqpStatus status = SqpStatus::kIterationLimit;
  std::uint64_t sequence = 0;  ///< 1 for the first published solution, +1 for each one after
  /// The walk that made it has ended: the plan stands (the probing walk's own stop; the crawl's
  /// stop once its last swing is down and the base has moved over the feet).
  bool finished = false;
};

/// Figures of the crawl that config::GaitConfig does not hold (project values): a value.
struct CrawlWalkerSettings {
  double swing_fraction = 0.5;  ///< part of each leg's slot spent swinging, (0, 1)
  /// CoM distance inside the support triangle that the base reference aims for during a swing, m,
  /// >= 0 (limited by the triangle: at most its inradius is reached).
  double com_margin_m = 0.06;
  int first_leg = 3;            ///< leg that swings first in a stride (RL: hind first), 0..3
  bool support_polygon = true;  ///< support-polygon constraint on the next swing leg
  /// Duration of the base's move to the standing pose after Stop, s, (0, 10].
  double stop_shift_s = 0.5;
  /// The stop is over once the base (x0's) is this close to that pose horizontally after the
  /// move, m, (0, 0.2]; or, should it lag behind, another stop_shift_s later.
  double stop_tolerance_m = 0.01;
  /// The support polygon begins this long before the lift-off, s, [0, 10].
  double support_polygon_lead_s = 0.2;
};

/// The MPC's crawl: an identity (non-copyable; the solver refers to the problem it owns).
class CrawlWalker {
 public:
  /// Builds the locomotion problem and the SQP (allocates). Throws std::invalid_argument naming
  /// the field, its value and the allowed range for a bad MpcConfig (MakeLocomotionProblem,
  /// MakeSqpSettings), GaitConfig (stride_duration_s in (0, 60], target_distance_m in [0, 0.5],
  /// step_height_m in (0, 0.3], nominal_height_m in [0.1, 1], liftoff_velocity_mps in [0, 2],
  /// touchdown_velocity_mps in [-2, 0]) or settings.
  CrawlWalker(const CentroidalModel& model, const config::MpcConfig& mpc,
              const config::GaitConfig& gait, const CrawlWalkerSettings& settings = {});
  CrawlWalker(const CrawlWalker&) = delete;
  CrawlWalker& operator=(const CrawlWalker&) = delete;

  /// A standing plan at x0 (time t, s): x0's horizontal position and yaw, level, at the nominal
  /// height above x0's feet; the feet where x0 has them. Ends any walk at once. Real-time safe.
  void Stand(double t, const StateVector& x0);
  /// Starts a crawl at t from x0 in `direction_B` (a unit vector in the base heading frame, x
  /// forward; it is normalised; a zero vector steps in place; a non-finite one is ignored) at
  /// `speed_mps`: each stride moves the base min(speed x stride_duration_s, target_distance_m),
  /// so the gait's pace (target_distance_m / stride_duration_s) is the fastest and a slower walk
  /// takes shorter steps in the same time (+infinity, the default: the pace; a speed that is not
  /// a positive number is ignored). While walking it changes the direction and the speed of the
  /// strides planned from then on; during a stop it walks on after the swing in progress; once
  /// the plan has run out (a finished stop, or no Step for a stride) it starts afresh from x0.
  /// Real-time safe.
  void Walk(double t, const StateVector& x0, const Eigen::Vector2d& direction_B,
            double speed_mps = std::numeric_limits<double>::infinity());
  /// The base's advance per stride the strides planned from now on take, m.
  double step_length() const { return step_m_; }
  /// Finishes the swing in progress (if any), cancels the later ones and moves the base over the
  /// feet to stand; takes effect at the next Step. Real-time safe.
  void Stop();
  /// Keeps the plan ahead of the horizon (plans the next stride from the last one's target
  /// before the horizon reaches its end), then runs the SQP's real-time iterations from x0 at t
  /// and publishes the solution when its status is usable. Real-time safe: allocates nothing,
  /// locks nothing, throws nothing.
  SqpStatus Step(double t, const StateVector& x0);
  /// `iterations` more SQP iterations from x0 at t on the current plan (start-up warm-up, before
  /// the real-time loop; real-time safe but as slow as that many Steps).
  SqpStatus WarmUp(double t, const StateVector& x0, int iterations);

  const MpcSolution& solution() const { return solution_; }
  /// True from Walk until a stop's last swing has touched down and the base has moved over the
  /// feet (stop_shift_s after it, once within stop_tolerance_m of the standing pose, or
  /// stop_shift_s later at most); the published solution's `finished` is its negation.
  bool walking() const { return walking_; }
  const SqpInfo& info() const { return solver_.info(); }
  const OptimalControlProblem& problem() const { return problem_; }
  const CrawlWalkerSettings& settings() const { return settings_; }

 private:
  struct PlannedSwing {
    int leg = 0;
    double t_liftoff = 0.0;
    double t_touchdown = 0.0;
    Vector3 p_touchdown = Vector3::Zero();
  };
  struct Waypoint {
    double t = 0.0;
    Vector6 pose = Vector6::Zero();  // p_WB, ZYX
  };
  static constexpr int kMaxSwings = 8;      // the stride in progress and the next
  static constexpr int kMaxWaypoints = 24;

  void Reset(double t, const StateVector& x0, bool walk);
  bool PlanStride();  // false when the swing or waypoint capacity is full
  void ApplyStop(double t);
  void DropPast(double t);
  void RebuildPlan(double t, const StateVector& x0);
  void AddWaypoint(double t, const Vector6& pose);
  Vector6 StandingPose(const std::array<Vector3, kNumFeet>& feet) const;
  void Publish(double t, SqpStatus status);

  config::GaitConfig gait_;
  CrawlWalkerSettings settings_;
  OptimalControlProblem problem_;
  SqpSolver solver_;
  double horizon_s_ = 1.0;
  std::array<Vector3, kNumFeet> p_BF_nominal_{};  // nominal stance feet in B

  bool walking_ = false;
  bool stop_requested_ = false;
  bool stopping_ = false;
  Eigen::Vector2d direction_B_ = Eigen::Vector2d::UnitX();
  double step_m_ = 0.0;  // base advance per stride (Walk's speed), m
  double yaw_ = 0.0;
  double height_ = 0.0;            // base reference height, m
  Vector6 stride_target_ = Vector6::Zero();  // target pose of the last planned stride
  double planned_end_ = 0.0;       // touch-down of the last planned swing
  double t_stand_ = 0.0;           // a stop's move over the feet ends
  Eigen::Vector2d stand_xy_ = Eigen::Vector2d::Zero();  // ... there
  std::array<Vector3, kNumFeet> planned_feet_{};  // footholds after every planned swing
  std::array<Vector3, kNumFeet> stance_feet_{};   // where x0 last had each stance foot
  std::array<PlannedSwing, kMaxSwings> swings_{};
  int num_swings_ = 0;
  std::array<Waypoint, kMaxWaypoints> waypoints_{};
  int num_waypoints_ = 0;
  MpcSolution solution_;
};

}  // namespace surefoot::mpc
