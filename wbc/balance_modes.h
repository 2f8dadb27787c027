#pragma once
/// @file
/// The WBC's modes, as references for WholeBodyController (whole_body_controller.h):
/// - stand: all four feet in stance, the base level at the stand height above the stance feet,
///   holding the horizontal position and yaw it had when the mode began;
/// - three-leg stance with one foot lifted (the state every probe starts from, paper Sec. II-D
///   step 4): the CoM first moves into the support triangle of the other three feet with a
///   margin, the leg is unloaded gradually, the foot is lifted and held; on request it is put
///   down again (down to its lift-off point, then a little lower until contact), loaded
///   gradually, and the CoM returns;
/// - track: a reference given from outside each cycle (the MPC's policy), passed through.
/// Timing uses the estimate's stamps.

#include <array>
#include <chrono>
#include <cstdint>
#include <string_view>

#include "config/controller_config.h"
#include "estimation/estimator.h"
#include "model/robot_model.h"
#include "wbc/whole_body_controller.h"

namespace surefoot::wbc {

enum class WbcMode : std::uint8_t { kStand = 0, kThreeLegStance, kTrack };

/// Phases of the three-leg stance, in order.
enum class LiftPhase : std::uint8_t {
  kNone = 0,   ///< not in three-leg stance
  kShiftCom,   ///< moving the CoM into the support triangle of the other three feet
  kUnload,     ///< ramping the leg's normal force down to zero
  kLift,       ///< raising the foot
  kHold,       ///< holding the foot up (until RequestPutDown)
  kLower,      ///< lowering the foot to its lift-off point and below, until contact
  kReload,     ///< pressing the foot down with a rising normal force
  kShiftBack,  ///< moving the CoM back to the four-leg stand position (then stand)
};

std::string_view ToString(WbcMode mode);
std::string_view ToString(LiftPhase phase);

/// The modes' figures are config::BalanceConfig (section balance of config/controller.yaml); the
/// stand height is gait.nominal_height_m. Throws std::invalid_argument naming the field and value
/// of an out-of-range figure (the loader refuses such files first, with file and line).
void Validate(const config::BalanceConfig& settings);

/// The mode logic: a value (copyable, no heap). It reads the model for the foot radius.
class BalanceModes {
 public:
  /// `stand_height_m`: trunk origin above the stance feet's ground, m, in (0.1, 0.7). Validates
  /// both (throws std::invalid_argument). `model` must outlive it.
  BalanceModes(const model::RobotModel& model, const config::BalanceConfig& settings,
               double stand_height_m);

  /// Enters stand from the estimated state: holds the current x, y and yaw, and moves the height
  /// to the stand height over height_change_duration_s.
  void Start(const estimation::EstimatedState& state);

  /// Begins the three-leg stance lifting `leg` (0..3). Only from stand (returns false otherwise).
  bool RequestLiftFoot(int leg);
  /// Puts the lifted foot down. Only while it is held (returns false otherwise).
  bool RequestPutDown();
  /// Switches to tracking `reference` (SetTrackingReference) from the next Update; only from
  /// stand. Returns false otherwise.
  bool RequestTrack();
  /// Back to stand from tracking, at the current position.
  void RequestStand();
  /// The reference passed through in track mode.
  void SetTrackingReference(const WbcReference& reference) { track_ = reference; }

  /// The reference for this cycle. `last` is the WBC's previous output (the leg's force at the
  /// start of unloading). Real-time safe.
  const WbcReference& Update(const estimation::EstimatedState& state, const WbcOutput& last);

  WbcMode mode() const { return mode_; }
  LiftPhase phase() const { return phase_; }
  /// The lifted (or about to be lifted) leg; -1 when none.
  int lifted_leg() const { return leg_; }
  const WbcReference& reference() const { return reference_; }
  /// The stand reference (base pose held in stand), for building a tracking reference around it.
  const WbcReference& stand_reference() const { return stand_; }
  /// Stance legs the current reference plans and trusts as supports (for the estimator's
  /// planned_stance): stance and not WbcReference::untrusted_stance.
  std::array<bool, model::kNumLegs> planned_stance() const {
    std::array<bool, model::kNumLegs> planned{};
    for (std::size_t l = 0; l < planned.size(); ++l) {
      planned[l] = reference_.stance[l] && !reference_.untrusted_stance[l];
    }
    return planned;
  }
  const config::BalanceConfig& settings() const { return settings_; }
  double stand_height_m() const { return stand_height_m_; }

 private:
  double Elapsed(const estimation::EstimatedState& state) const;
  void EnterPhase(LiftPhase phase, const estimation::EstimatedState& state);
  double GroundHeight(const estimation::EstimatedState& state) const;
  void UpdateStand(const estimation::EstimatedState& state);
  void UpdateThreeLeg(const estimation::EstimatedState& state, const WbcOutput& last);

  const model::RobotModel* model_;
  config::BalanceConfig settings_;
  double stand_height_m_;
  WbcMode mode_ = WbcMode::kStand;
  LiftPhase phase_ = LiftPhase::kNone;
  int leg_ = -1;
  bool put_down_requested_ = false;
  bool track_requested_ = false;
  std::chrono::nanoseconds phase_start_{0};
  // Stand: the held horizontal position and yaw, and the height transition.
  Eigen::Vector2d stand_xy_ = Eigen::Vector2d::Zero();
  double stand_yaw_ = 0.0;
  double start_height_ = 0.0;
  std::chrono::nanoseconds stand_start_{0};
  // Three-leg stance.
  Eigen::Vector2d shift_from_ = Eigen::Vector2d::Zero();  // base x, y at the start of a shift
  Eigen::Vector2d shift_to_ = Eigen::Vector2d::Zero();
  double unload_from_n_ = 0.0;
  model::Vector3 p_liftoff_ = model::Vector3::Zero();
  model::Vector3 p_lower_from_ = model::Vector3::Zero();
  WbcReference stand_;
  WbcReference track_;
  WbcReference reference_;
};

}  // namespace surefoot::wbc
