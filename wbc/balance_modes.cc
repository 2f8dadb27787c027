#include "wbc/balance_modes.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "model/support_polygon.h"

namespace surefoot::wbc {
namespace {

// Quintic blend from 0 to 1 over x in [0, 1] with zero rate and acceleration at both ends.
struct Blend {
  double s = 0.0;
  double ds_dt = 0.0;
  double d2s_dt2 = 0.0;
};

Blend CalcBlend(double elapsed_s, double duration_s) {
  const double x = std::clamp(elapsed_s / duration_s, 0.0, 1.0);
  Blend b;
  b.s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
  b.ds_dt = 30.0 * x * x * (1.0 - x) * (1.0 - x) / duration_s;
  b.d2s_dt2 = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (duration_s * duration_s);
  return b;
}

// Width of the normal-force band the reloading foot is held in, N.
constexpr double kReloadBand = 10.0;

double YawOf(const model::Matrix3& R) { return std::atan2(R(1, 0), R(0, 0)); }

model::Matrix3 YawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, model::Vector3::UnitZ()).toRotationMatrix();
}

void RequirePositive(double value, const char* field) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << "balance modes: " << field << " = " << value << " is out of range (allowed > 0)";
  throw std::invalid_argument(message.str());
}

}  // namespace

std::string_view ToString(WbcMode mode) {
  switch (mode) {
    case WbcMode::kStand: return "stand";
    case WbcMode::kThreeLegStance: return "three_leg_stance";
    case WbcMode::kTrack: return "track";
  }
  return "unknown";
}

std::string_view ToString(LiftPhase phase) {
  switch (phase) {
    case LiftPhase::kNone: return "none";
    case LiftPhase::kShiftCom: return "shift_com";
    case LiftPhase::kUnload: return "unload";
    case LiftPhase::kLift: return "lift";
    case LiftPhase::kHold: return "hold";
    case LiftPhase::kLower: return "lower";
    case LiftPhase::kReload: return "reload";
    case LiftPhase::kShiftBack: return "shift_back";
  }
  return "unknown";
}

void Validate(const config::BalanceConfig& s) {
  if (!(std::isfinite(s.com_margin_m) && s.com_margin_m >= 0.0)) {
    std::ostringstream message;
    message << "balance modes: com_margin_m = " << s.com_margin_m << " is out of range (allowed >= 0)";
    throw std::invalid_argument(message.str());
  }
  if (!(std::isfinite(s.press_depth_m) && s.press_depth_m >= 0.0)) {
    std::ostringstream message;
    message << "balance modes: press_depth_m = " << s.press_depth_m << " is out of range (allowed >= 0)";
    throw std::invalid_argument(message.str());
  }
  RequirePositive(s.shift_duration_s, "shift_duration_s");
  RequirePositive(s.unload_duration_s, "unload_duration_s");
  RequirePositive(s.lift_height_m, "lift_height_m");
  RequirePositive(s.lift_duration_s, "lift_duration_s");
  RequirePositive(s.lower_duration_s, "lower_duration_s");
  RequirePositive(s.reload_duration_s, "reload_duration_s");
  RequirePositive(s.reload_force_n, "reload_force_n");
  RequirePositive(s.height_change_duration_s, "height_change_duration_s");
}

BalanceModes::BalanceModes(const model::RobotModel& model, const config::BalanceConfig& settings,
                           double stand_height_m)
    : model_(&model), settings_(settings), stand_height_m_(stand_height_m) {
  if (!(stand_height_m_ > 0.1 && stand_height_m_ < 0.7)) {
    std::ostringstream message;
    message << "balance modes: stand_height_m = " << stand_height_m_
            << " is out of range (allowed (0.1, 0.7))";
    throw std::invalid_argument(message.str());
  }
  Validate(settings_);
}

double BalanceModes::Elapsed(const estimation::EstimatedState& state) const {
  return std::chrono::duration<double>(state.stamp - phase_start_).count();
}

double BalanceModes::GroundHeight(const estimation::EstimatedState& state) const {
  double sum = 0.0;
  int count = 0;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    if (leg == leg_ && mode_ == WbcMode::kThreeLegStance) continue;
    sum += state.p_WF[static_cast<std::size_t>(leg)].z();
    ++count;
  }
  return sum / count - model_->foot_radius();
}

void BalanceModes::Start(const estimation::EstimatedState& state) {
  mode_ = WbcMode::kStand;
  phase_ = LiftPhase::kNone;
  leg_ = -1;
  put_down_requested_ = false;
  track_requested_ = false;
  stand_xy_ = state.base.X_WB.translation().head<2>();
  stand_yaw_ = YawOf(state.base.X_WB.linear());
  start_height_ = state.base.X_WB.translation().z() - GroundHeight(state);
  stand_start_ = state.stamp;
  UpdateStand(state);
  track_ = reference_;
}

bool BalanceModes::RequestLiftFoot(int leg) {
  if (mode_ != WbcMode::kStand || leg < 0 || leg >= model::kNumLegs) return false;
  mode_ = WbcMode::kThreeLegStance;
  leg_ = leg;
  phase_ = LiftPhase::kNone;  // entered at the next Update, which has the state
  put_down_requested_ = false;
  return true;
}

bool BalanceModes::RequestPutDown() {
  if (phase_ != LiftPhase::kHold) return false;
  put_down_requested_ = true;
  return true;
}

bool BalanceModes::RequestTrack() {
  if (mode_ != WbcMode::kStand) return false;
  track_requested_ = true;
  return true;
}

void BalanceModes::RequestStand() {
  if (mode_ == WbcMode::kTrack) {
    mode_ = WbcMode::kStand;
    stand_xy_ = track_.p_WB.head<2>();
    stand_yaw_ = YawOf(track_.R_WB);
  }
  track_requested_ = false;
}

void BalanceModes::UpdateStand(const estimation::EstimatedState& state) {
  const Blend b = CalcBlend(std::chrono::duration<double>(state.stamp - stand_start_).count(),
                            settings_.height_change_duration_s);
  const double height = start_height_ + b.s * (stand_height_m_ - start_height_);
  WbcReference& r = stand_;
  r = WbcReference{};
  r.p_WB = model::Vector3(stand_xy_.x(), stand_xy_.y(), GroundHeight(state) + height);
  r.v_WB.z() = b.ds_dt * (stand_height_m_ - start_height_);
  r.a_WB.z() = b.d2s_dt2 * (stand_height_m_ - start_height_);
  r.R_WB = YawRotation(stand_yaw_);
  for (int leg = 0; leg < model::kNumLegs; ++leg) r.p_WF[static_cast<std::size_t>(leg)] = state.p_WF[static_cast<std::size_t>(leg)];
  reference_ = r;
}

void BalanceModes::EnterPhase(LiftPhase phase, const estimation::EstimatedState& state) {
  phase_ = phase;
  phase_start_ = state.stamp;
}

void BalanceModes::UpdateThreeLeg(const estimation::EstimatedState& state, const WbcOutput& last) {
  const auto k = static_cast<std::size_t>(leg_);
  if (phase_ == LiftPhase::kNone) {
    // Aim the CoM at the nearest point with the margin inside the other three feet's triangle;
    // the base moves by the same horizontal offset.
    model::Triangle2 triangle;
    std::size_t corner = 0;
    for (int other = 0; other < model::kNumLegs; ++other) {
      if (other == leg_) continue;
      triangle[corner++] = state.p_WF[static_cast<std::size_t>(other)].head<2>();
    }
    const Eigen::Vector2d com = state.p_WCm.head<2>();
    const Eigen::Vector2d target =
        model::CalcNearestPointWithMargin(triangle, com, settings_.com_margin_m);
    shift_from_ = stand_xy_;
    shift_to_ = stand_xy_ + (target - com);
    EnterPhase(LiftPhase::kShiftCom, state);
  }
  const double elapsed = Elapsed(state);
  switch (phase_) {
    case LiftPhase::kShiftCom:
      if (elapsed >= settings_.shift_duration_s) {
        unload_from_n_ = std::max(0.0, last.f_WF[k].dot(state.surface_normal_W));
        EnterPhase(LiftPhase::kUnload, state);
      }
      break;
    case LiftPhase::kUnload:
      if (elapsed >= settings_.unload_duration_s) {
        p_liftoff_ = state.p_WF[k];
        EnterPhase(LiftPhase::kLift, state);
      }
      break;
    case LiftPhase::kLift:
      if (elapsed >= settings_.lift_duration_s) EnterPhase(LiftPhase::kHold, state);
      break;
    case LiftPhase::kHold:
      if (put_down_requested_) {
        put_down_requested_ = false;
        p_lower_from_ = p_liftoff_ + settings_.lift_height_m * model::Vector3::UnitZ();
        EnterPhase(LiftPhase::kLower, state);
      }
      break;
    case LiftPhase::kLower:
      // Contact ends the descent, whether early or at the end of the planned path.
      if (elapsed >= settings_.lower_duration_s || state.in_contact[k]) {
        EnterPhase(LiftPhase::kReload, state);
      }
      break;
    case LiftPhase::kReload:
      if (elapsed >= settings_.reload_duration_s) {
        shift_from_ = shift_to_;
        shift_to_ = stand_xy_;
        EnterPhase(LiftPhase::kShiftBack, state);
      }
      break;
    case LiftPhase::kShiftBack:
      if (elapsed >= settings_.shift_duration_s) {
        mode_ = WbcMode::kStand;
        phase_ = LiftPhase::kNone;
        leg_ = -1;
        UpdateStand(state);
        return;
      }
      break;
    case LiftPhase::kNone:
      break;
  }

  const double t = Elapsed(state);
  WbcReference& r = reference_;
  r = WbcReference{};
  r.R_WB = YawRotation(stand_yaw_);
  Blend shift;
  shift.s = 1.0;
  if (phase_ == LiftPhase::kShiftCom || phase_ == LiftPhase::kShiftBack) {
    shift = CalcBlend(t, settings_.shift_duration_s);
  }
  const Eigen::Vector2d d = shift_to_ - shift_from_;
  r.p_WB.head<2>() = shift_from_ + shift.s * d;
  r.v_WB.head<2>() = shift.ds_dt * d;
  r.a_WB.head<2>() = shift.d2s_dt2 * d;
  r.p_WB.z() = GroundHeight(state) + stand_height_m_;
  for (int leg = 0; leg < model::kNumLegs; ++leg) r.p_WF[static_cast<std::size_t>(leg)] = state.p_WF[static_cast<std::size_t>(leg)];

  const bool swing = phase_ == LiftPhase::kLift || phase_ == LiftPhase::kHold || phase_ == LiftPhase::kLower;
  r.stance[k] = !swing;
  if (phase_ == LiftPhase::kUnload) {
    r.max_normal_force_n[k] = (1.0 - CalcBlend(t, settings_.unload_duration_s).s) * unload_from_n_;
  } else if (phase_ == LiftPhase::kReload) {
    // The foot's load follows the ramp within a narrow band, so that it rises steadily from zero
    // whatever share the wrench alone would give it.
    const double press = CalcBlend(t, settings_.reload_duration_s).s * settings_.reload_force_n;
    r.min_normal_force_n[k] = press;
    r.max_normal_force_n[k] = press + kReloadBand;
  } else if (phase_ == LiftPhase::kShiftBack) {
    // The QP loads the leg more as the CoM comes back; the press fades out meanwhile.
    r.min_normal_force_n[k] = (1.0 - shift.s) * settings_.reload_force_n;
  }
  if (phase_ == LiftPhase::kLift) {
    const Blend b = CalcBlend(t, settings_.lift_duration_s);
    r.p_WF[k] = p_liftoff_ + b.s * settings_.lift_height_m * model::Vector3::UnitZ();
    r.v_WF[k] = b.ds_dt * settings_.lift_height_m * model::Vector3::UnitZ();
  } else if (phase_ == LiftPhase::kHold) {
    r.p_WF[k] = p_liftoff_ + settings_.lift_height_m * model::Vector3::UnitZ();
  } else if (phase_ == LiftPhase::kLower) {
    const Blend b = CalcBlend(t, settings_.lower_duration_s);
    const model::Vector3 p_end = p_liftoff_ - settings_.press_depth_m * model::Vector3::UnitZ();
    r.p_WF[k] = p_lower_from_ + b.s * (p_end - p_lower_from_);
    r.v_WF[k] = b.ds_dt * (p_end - p_lower_from_);
  }
}

const WbcReference& BalanceModes::Update(const estimation::EstimatedState& state,
                                         const WbcOutput& last) {
  if (track_requested_ && mode_ == WbcMode::kStand) {
    mode_ = WbcMode::kTrack;
    track_requested_ = false;
  }
  switch (mode_) {
    case WbcMode::kStand:
      UpdateStand(state);
      break;
    case WbcMode::kThreeLegStance:
      UpdateThreeLeg(state, last);
      break;
    case WbcMode::kTrack:
      reference_ = track_;
      break;
  }
  return reference_;
}

}  // namespace surefoot::wbc
