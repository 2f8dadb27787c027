#pragma once
/// @file
/// The bridge between the MPC (mpc/walk/crawl_walker.h) and the WBC: the MPC's initial state from
/// the estimate, and the WBC's reference from the MPC's solution (paper Sec. II: the WBC tracks
/// the MPC's trajectories, its forces as the QP's bias). Both allocation-free.

#include "estimation/estimator.h"
#include "mpc/ocp/centroidal_model.h"
#include "mpc/walk/crawl_walker.h"
#include "wbc/whole_body_controller.h"

namespace surefoot::wbc {

/// x0 for the MPC from the estimate: the centroidal momentum per unit mass from the centroidal
/// momentum matrix and the estimated velocities (linear: the CoM velocity; angular: about the
/// CoM, in W), the estimated base pose (position of the trunk origin, ZYX Euler angles: yaw,
/// pitch, roll) and the measured joint angles. Allocation-free.
mpc::StateVector CalcCentroidalState(const mpc::CentroidalModel& model,
                                     const estimation::EstimatedState& state);

/// How MakeTrackingReference builds the swing feet and the lift-off: a value.
struct TrackingReferenceSettings {
  /// Swing feet on the plan's swing splines (true) or where the policy's joints put them by
  /// forward kinematics (false).
  bool swing_from_plan = true;
  /// Before a scheduled lift-off the foot's normal-force cap ramps linearly from `unload_cap_n`
  /// down to zero over this time, s (0: no ramp), so that the WBC unloads the leg as the MPC does.
  double unload_duration_s = 0.2;
  double unload_cap_n = 250.0;
  /// With an estimate given: a swing foot whose contact the estimator reports in the last
  /// `early_contact_window` fraction of its swing is put in stance (an early touch-down).
  double early_contact_window = 0.3;
  /// Weight of the probing foot's MPC force while the plan presses an envelope force with it
  /// (WbcReference::force_tracking_weight; config wbc.probing_force_weight).
  double probing_force_weight = 1.0;
};

/// The WBC's reference at time t (s, the MPC's clock) from `solution`: base pose and twist from
/// the optimised state (the base velocity of the centroidal model's kinematics), acceleration
/// feed-forward from the optimised forces (sum f / m + g and the angular momentum's rate),
/// contact forces from the input as the QP's bias, stance flags from the plan's schedule, and
/// the swing feet (see TrackingReferenceSettings). Fields that this does not set keep their
/// WbcReference defaults. Allocation-free.
void MakeTrackingReference(const mpc::CentroidalModel& model, const mpc::MpcSolution& solution,
                           double t, WbcReference* out);

/// The same with `settings`; when `estimate` is not null its detected contacts end a swing
/// early (see TrackingReferenceSettings::early_contact_window). Allocation-free.
void MakeTrackingReference(const mpc::CentroidalModel& model, const mpc::MpcSolution& solution,
                           double t, const TrackingReferenceSettings& settings,
                           const estimation::EstimatedState* estimate, WbcReference* out);

}  // namespace surefoot::wbc
