#pragma once
/// @file
/// Contact forces from measured joint torques, and contact detection from them (paper Sec. II-D,
/// step 4: "the foot is considered in contact only after three successive positive contact
/// measurements").
///
/// The estimate of leg i's ground reaction force is the paper's
///
///     f_i = -(J_i^T)^-1 (tau_i - h_i),
///
/// from the leg's rows of the equations of motion M vdot + h = S^T tau + sum_i J_i^T f_i with the
/// inertial term M_i vdot dropped. It is therefore valid only quasi-statically: the leg's joints
/// and the base accelerate little, as when a stance foot presses on the ground or a foot probes a
/// foothold slowly. During fast swing or impacts the dropped term shows up as a force error (the
/// detector's successive-sample rule is what keeps impact transients out).
///
/// The force acts at the contact point, a foot radius below the foot sphere's centre along the
/// surface normal, so J_i is the contact point's Jacobian (contact_jacobians.h); the Estimator
/// (estimator.h) runs CalcContactForces so each cycle, the one path from torques to forces.
///
/// Real-time: CalcContactForces and ContactDetector::Update allocate nothing, lock nothing and
/// throw nothing.

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

#include "config/controller_config.h"
#include "model/algorithms.h"
#include "model/robot_model.h"

namespace surefoot::estimation {

/// Smallest singular value of a leg Jacobian (m) for which a force estimate is given: below it a
/// torque error of 1 N m would be a force error of more than 100 N (the stretched or folded leg).
inline constexpr double kMinLegJacobianSingularValue = 0.01;

/// One leg's estimated ground reaction force (the force the ground exerts on the foot): a value.
/// When `valid` is false every force is NaN.
struct LegContactForce {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  model::Vector3 f_B = model::Vector3::Constant(kNaN);  ///< N, in B
  model::Vector3 f_W = model::Vector3::Constant(kNaN);  ///< N, in W
  /// Component along the surface normal n_W, N; positive when the ground pushes the foot.
  double normal_force = kNaN;
  bool valid = false;  ///< false: a non-finite input or a near-singular leg Jacobian
};

/// f_B = -(J^T)^-1 (tau - h) for one leg: `J_BF_leg` = d p_BF / d q_leg (3x3, in B), `tau_leg` the
/// measured joint torques (N m), `h_leg` the leg's bias torques (N m). Returns false and writes NaN
/// when an input is not finite or J's smallest singular value is below
/// kMinLegJacobianSingularValue. Real-time safe.
bool CalcLegContactForce(const model::Matrix3& J_BF_leg, const model::Vector3& tau_leg,
                         const model::Vector3& h_leg, model::Vector3* f_B);

using LegContactForces = std::array<LegContactForce, model::kNumLegs>;

/// Every leg's ground reaction force from measured joint torques: CalcLegContactForce with
/// J = R_WB^T times the leg's joint columns of `J_WC` (the contact points' Jacobians,
/// CalcContactJacobians of contact_jacobians.h, rows in W), f_W = R_WB f_B and the normal force
/// along `n_W` (unit, in W; the normal the contact points were placed with). `tau`: measured
/// joint torques, N m, Surefoot joint order; `h`: the nonlinear effects at the same state
/// (model::CalcNonlinearEffects). Real-time.
void CalcContactForces(const std::array<model::Matrix3x18, model::kNumLegs>& J_WC,
                       const model::Matrix3& R_WB, const model::Vector12& tau,
                       const model::Vector18& h, const model::Vector3& n_W,
                       LegContactForces* forces);

/// What a leg's contact state says against what the plan expects (the probing state machine's
/// DETECT_CONTACT step: an early contact starts probing where it happened; a missing one makes the
/// foot keep descending).
enum class ContactReport : std::uint8_t {
  kSwing = 0,       ///< no contact, none expected
  kEarlyContact,    ///< contact detected before the plan expects it
  kContact,         ///< contact detected where the plan expects it
  kMissingContact,  ///< the plan expects contact but none is detected
};

/// Lower-case name ("swing", "early contact", "contact", "missing contact").
std::string_view ToString(ContactReport report);

/// Change of a leg's contact state in one sample.
enum class ContactEvent : std::uint8_t {
  kNone = 0,
  kTouchDown,  ///< contact declared this sample
  kLiftOff,    ///< contact ended this sample
};

/// Contact detection for the four legs: a leg is in contact once its normal force has exceeded the
/// threshold on `contact_samples` successive samples, and out of contact once it has stayed at or
/// below it on as many successive samples (the same debounce both ways, so that impact bounces
/// neither make nor break a contact). A NaN force (no estimate) counts as no contact evidence.
/// A value (copyable). Starts with every leg out of contact.
class ContactDetector {
 public:
  /// Takes estimation.contact_force_threshold_n (N, finite, > 0) and estimation.contact_samples
  /// (>= 1). Throws std::invalid_argument naming the field, its value and the allowed range.
  explicit ContactDetector(const config::EstimationConfig& config);

  /// Feeds one sample of the four legs' normal forces (N). Returns each leg's event. Real-time.
  std::array<ContactEvent, model::kNumLegs> Update(
      const std::array<double, model::kNumLegs>& normal_force);

  /// Classifies `leg` against the plan (`contact_expected`: the planned touch-down has come).
  ContactReport Classify(int leg, bool contact_expected) const;

  bool in_contact(int leg) const { return legs_[static_cast<std::size_t>(leg)].in_contact; }
  /// Successive samples so far that argue against the current state (0 after every event).
  int pending_samples(int leg) const { return legs_[static_cast<std::size_t>(leg)].pending; }
  /// Sets every leg out of contact (e.g. when the robot is lifted or the controller restarts).
  void Reset();

  double threshold_n() const { return threshold_n_; }
  int samples() const { return samples_; }

 private:
  struct LegState {
    bool in_contact = false;
    int pending = 0;
  };

  double threshold_n_;
  int samples_;
  std::array<LegState, model::kNumLegs> legs_{};
};

}  // namespace surefoot::estimation
