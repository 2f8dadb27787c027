#pragma once
/// @file
/// What the stride TO hands to the probing state machine (paper Sec. II-B 6 and II-C): the GRF
/// envelope of the probing foot, i.e. the forces at which each of f_x, f_y, f_z is smallest and
/// largest over its stance at its optimised touch-down position, the optimised touch-down
/// positions of all legs, and the probing sequence that presses each envelope force in turn.
/// Forces are contact forces on the robot, in W, N (the input's convention, mpc/ocp/types.h).

#include <array>
#include <limits>

#include "config/controller_config.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/ocp/plan.h"
#include "mpc/to/stride_optimizer.h"

namespace surefoot::mpc {

/// The six envelope forces, in this order.
enum class EnvelopeForce { kMinX = 0, kMaxX, kMinY, kMaxY, kMinZ, kMaxZ };
inline constexpr int kNumEnvelopeForces = 6;

/// One force of the trajectory and when it acts. A value.
struct ForceSample {
  Vector3 f_W = Vector3::Zero();  ///< N, on the robot, in W
  double t = 0.0;                 ///< s, start of the interval that applies it
};

/// The GRF envelope of one foot. A value.
struct GrfEnvelope {
  int leg = -1;
  Vector3 p_WF = Vector3::Zero();  ///< the foot's optimised touch-down position, m
  double t_touchdown = 0.0;        ///< s, the stance analysed is [t_touchdown, t_end)
  double t_end = 0.0;
  std::array<ForceSample, kNumEnvelopeForces> forces{};  ///< by EnvelopeForce

  const ForceSample& operator[](EnvelopeForce e) const {
    return forces[static_cast<std::size_t>(e)];
  }
  /// Componentwise minimum and maximum force over the stance.
  Vector3 f_min_W() const;
  Vector3 f_max_W() const;
};

/// Where one swing of the plan's schedule touched down in the optimised trajectory. A value.
struct OptimizedTouchdown {
  int swing = -1;                            ///< index into the plan's schedule
  int leg = -1;
  double t = 0.0;                            ///< s, the first stance node after the swing
  Vector3 p_WF = Vector3::Zero();            ///< optimised position, m
  Vector3 p_WF_reference = Vector3::Zero();  ///< the plan's target (the VFA's choice)
  bool has_region = false;
  /// min over the region's half-spaces of A p + b (m; >= 0 inside), +inf without a region.
  double region_margin = std::numeric_limits<double>::infinity();
};

/// The TO's output for the state machine. A value.
struct StrideResult {
  GrfEnvelope envelope;
  std::array<OptimizedTouchdown, ModeSchedule::kMaxSwings> touchdowns{};
  int num_touchdowns = 0;  ///< swings that touched down inside the trajectory, in schedule order
};

/// The touch-downs of every swing in `plan` that ends inside `trajectory`, in schedule order, into
/// *out; returns their number. The trajectory must come from a solve over this plan.
int CalcTouchdowns(const CentroidalModel& model, const Plan& plan,
                   const StrideTrajectory& trajectory,
                   std::array<OptimizedTouchdown, ModeSchedule::kMaxSwings>* out);

/// The envelope of `leg` over its stance after its first swing in `plan` (until its next lift-off
/// or the end of the trajectory). Throws std::invalid_argument naming the leg when it is not
/// 0..3, has no swing in the plan, or does not stand for at least one interval after the swing
/// inside the trajectory.
GrfEnvelope CalcGrfEnvelope(const CentroidalModel& model, const Plan& plan,
                            const StrideTrajectory& trajectory, int leg);

/// Envelope of the probing leg (the first swing's leg unless plan.probing.leg is set) and all
/// touch-downs. Throws as CalcGrfEnvelope, and when the plan has no swing.
StrideResult CalcStrideResult(const CentroidalModel& model, const Plan& plan,
                              const StrideTrajectory& trajectory);

/// The forces the probing foot presses, one after another, each held for
/// ProbingConfig::envelope_hold_s. A value.
struct ProbingSequence {
  int leg = -1;
  std::array<ProbingForceSegment, kNumEnvelopeForces> segments{};
  double t_begin() const { return segments.front().t_begin; }
  double t_end() const { return segments.back().t_end; }
  /// Sets spec->leg and its forces to this sequence (the support polygon window is the caller's).
  void ApplyTo(ProbingSpec* spec) const;
};

/// The six envelope forces from t_begin, ordered by increasing normal (z) force so that the
/// foothold is loaded gradually and the heaviest load comes last (equal ones in envelope order).
/// Allocation-free (the state machine calls it on the mpc thread). Throws std::invalid_argument
/// when envelope_hold_s is not > 0 and finite, or t_begin is not finite.
ProbingSequence MakeProbingSequence(const GrfEnvelope& envelope, double t_begin,
                                    const config::ProbingConfig& probing);

}  // namespace surefoot::mpc
