#include "wbc/whole_body_controller.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "estimation/contact_jacobians.h"
#include "model/algorithms.h"
#include "model/spatial.h"

namespace surefoot::wbc {
namespace {

constexpr int kMaxVariables = 3 * model::kNumLegs;
constexpr int kRowsPerLeg = 6;  // normal-force bounds and the four faces of the pyramid
constexpr int kMaxInequalities = kRowsPerLeg * model::kNumLegs;

[[noreturn]] void Refuse(const char* field, double value, const char* range) {
  std::ostringstream message;
  message << "whole-body controller: " << field << " = " << value << " is out of range (allowed "
          << range << ")";
  throw std::invalid_argument(message.str());
}

void RequireGains(const std::array<double, 3>& gains, const char* field) {
  for (double gain : gains) {
    if (!(std::isfinite(gain) && gain >= 0.0)) Refuse(field, gain, ">= 0, finite");
  }
}

// Per-axis gains in B applied to a W vector: R diag(k) R^T e.
model::Vector3 ApplyBaseGains(const model::Matrix3& R_WB, const std::array<double, 3>& k,
                              const model::Vector3& e_W) {
  const model::Vector3 e_B = R_WB.transpose() * e_W;
  return R_WB * model::Vector3(k[0] * e_B.x(), k[1] * e_B.y(), k[2] * e_B.z());
}

model::Vector3 LimitNorm(const model::Vector3& v, double limit) {
  const double norm = v.norm();
  return norm > limit ? model::Vector3(v * (limit / norm)) : v;
}

}  // namespace

void Validate(const config::WbcConfig& config) {
  RequireGains(config.kp_linear, "wbc.kp_linear");
  RequireGains(config.kd_linear, "wbc.kd_linear");
  RequireGains(config.kp_angular, "wbc.kp_angular");
  RequireGains(config.kd_angular, "wbc.kd_angular");
  RequireGains(config.kp_swing, "wbc.kp_swing");
  RequireGains(config.kd_swing, "wbc.kd_swing");
  if (!(std::isfinite(config.min_normal_force_n) && config.min_normal_force_n >= 0.0)) {
    Refuse("wbc.min_normal_force_n", config.min_normal_force_n, ">= 0");
  }
  if (!(std::isfinite(config.max_normal_force_n) &&
        config.max_normal_force_n > config.min_normal_force_n)) {
    Refuse("wbc.max_normal_force_n", config.max_normal_force_n, "> wbc.min_normal_force_n");
  }
  if (!(std::isfinite(config.force_bias_weight) && config.force_bias_weight > 0.0)) {
    // The bias term is what makes the QP strictly convex when the wrench leaves a null space.
    Refuse("wbc.force_bias_weight", config.force_bias_weight, "> 0");
  }
  if (!(std::isfinite(config.friction_coefficient) && config.friction_coefficient > 0.0)) {
    Refuse("wbc.friction_coefficient", config.friction_coefficient, "> 0");
  }
  for (double w : config.wrench_weights) {
    if (!(std::isfinite(w) && w > 0.0)) Refuse("wbc.wrench_weights", w, "> 0");
  }
  if (!(std::isfinite(config.max_compensated_force_n) && config.max_compensated_force_n > 0.0)) {
    Refuse("wbc.max_compensated_force_n", config.max_compensated_force_n, "> 0");
  }
  if (!(std::isfinite(config.max_compensated_torque_nm) &&
        config.max_compensated_torque_nm > 0.0)) {
    Refuse("wbc.max_compensated_torque_nm", config.max_compensated_torque_nm, "> 0");
  }
  if (!(config.stance_release_speed_mps > 0.0 && config.stance_release_speed_mps <= 10.0)) {
    Refuse("wbc.stance_release_speed_mps", config.stance_release_speed_mps, "(0, 10]");
  }
  if (!(config.torque_limit_fraction > 0.0 && config.torque_limit_fraction <= 1.0)) {
    Refuse("wbc.torque_limit_fraction", config.torque_limit_fraction, "(0, 1]");
  }
}

WholeBodyController::WholeBodyController(const model::RobotModel& model,
                                         const config::WbcConfig& config,
                                         const model::Vector3& g_W)
    : model_(model), config_(config), g_W_(g_W), mass_(model.total_mass()),
      data_(model), solver_(kMaxVariables, 0, kMaxInequalities) {
  Validate(config_);
  model::Configuration nominal;
  nominal.q = model::NominalStanceJoints();
  model::CalcCentroidalMomentumMatrix(model_, nominal, &data_);
  // Angular momentum about the CoM per base angular velocity, the joints still: the composite
  // rigid-body inertia (W = B at the identity pose).
  I_B_ = data_.A_G.block<3, 3>(3, 3);
  previous_stance_.fill(false);
}

void WholeBodyController::CalcDesiredWrench(const estimation::EstimatedState& state,
                                            const WbcReference& reference) {
  const model::Matrix3& R_WB = state.base.X_WB.linear();
  const model::Vector3 e_p = reference.p_WB - state.base.X_WB.translation();
  const model::Vector3 e_v = reference.v_WB - state.base.v_WB;
  const Eigen::AngleAxisd e_rotation(reference.R_WB * R_WB.transpose());
  const model::Vector3 e_R = e_rotation.angle() * e_rotation.axis();
  const model::Vector3 e_w = reference.w_WB - state.base.w_WB;
  const model::Matrix3 I_W = R_WB * I_B_ * R_WB.transpose();

  model::Vector6 w;
  w.head<3>() = mass_ * (reference.a_WB - g_W_) + ApplyBaseGains(R_WB, config_.kp_linear, e_p) +
                ApplyBaseGains(R_WB, config_.kd_linear, e_v);
  w.tail<3>() = I_W * reference.dw_WB + ApplyBaseGains(R_WB, config_.kp_angular, e_R) +
                ApplyBaseGains(R_WB, config_.kd_angular, e_w);
  output_.wrench_desired_W = w;

  output_.wrench_compensated_W.setZero();
  if (config_.compensate_disturbance && state.valid) {
    // The observer's torque is about the base origin; the wrench here is about the CoM.
    const model::Vector3 f_ext = state.external.wrench_W.head<3>();
    const model::Vector3 n_ext = state.external.wrench_W.tail<3>() +
                                 (state.base.X_WB.translation() - state.p_WCm).cross(f_ext);
    output_.wrench_compensated_W.head<3>() = LimitNorm(f_ext, config_.max_compensated_force_n);
    output_.wrench_compensated_W.tail<3>() = LimitNorm(n_ext, config_.max_compensated_torque_nm);
  }
}

bool WholeBodyController::DistributeForces(const estimation::EstimatedState& state,
                                           const WbcReference& reference) {
  int count = 0;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    if (reference.stance[static_cast<std::size_t>(leg)]) stance_legs_[static_cast<std::size_t>(count++)] = leg;
  }
  output_.stance_legs = count;
  for (auto& f : output_.f_WF) f.setZero();
  if (count == 0) return true;

  const model::Vector3 n = state.surface_normal_W.normalized();
  // Tangents: the base's x axis projected on the surface, and n x t1.
  model::Vector3 t1 = state.base.X_WB.linear().col(0) - state.base.X_WB.linear().col(0).dot(n) * n;
  if (t1.norm() < 1e-6) t1 = n.unitOrthogonal();
  t1.normalize();
  const model::Vector3 t2 = n.cross(t1);
  const double mu = config_.friction_coefficient / std::sqrt(2.0);

  const int nv = 3 * count;
  const int ni = kRowsPerLeg * count;
  A_.setZero();
  A_in_.setZero();
  Eigen::Matrix<double, 12, 1> f_bias = Eigen::Matrix<double, 12, 1>::Zero();
  for (int i = 0; i < count; ++i) {
    const int leg = stance_legs_[static_cast<std::size_t>(i)];
    const auto k = static_cast<std::size_t>(leg);
    const model::Vector3 p_CF =
        data_.p_WF[k] - model_.foot_radius() * n - data_.p_WCm;  // contact point about the CoM
    A_.block<3, 3>(0, 3 * i).setIdentity();
    A_.block<3, 3>(3, 3 * i) = model::spatial::Skew(p_CF);
    const double f_max = std::min(config_.max_normal_force_n, std::max(0.0, reference.max_normal_force_n[k]));
    const double f_min = std::min(std::max(config_.min_normal_force_n, reference.min_normal_force_n[k]), f_max);
    const int r = kRowsPerLeg * i;
    A_in_.block<1, 3>(r + 0, 3 * i) = n.transpose();
    b_in_[r + 0] = f_min;
    A_in_.block<1, 3>(r + 1, 3 * i) = -n.transpose();
    b_in_[r + 1] = -f_max;
    A_in_.block<1, 3>(r + 2, 3 * i) = (mu * n - t1).transpose();
    A_in_.block<1, 3>(r + 3, 3 * i) = (mu * n + t1).transpose();
    A_in_.block<1, 3>(r + 4, 3 * i) = (mu * n - t2).transpose();
    A_in_.block<1, 3>(r + 5, 3 * i) = (mu * n + t2).transpose();
    b_in_.segment<4>(r + 2).setZero();
    f_bias.segment<3>(3 * i) = reference.f_WF[k];
  }
  const model::Vector6 target = output_.wrench_desired_W - output_.wrench_compensated_W;
  Eigen::Matrix<double, 6, 1> S;
  for (int i = 0; i < 6; ++i) S[i] = config_.wrench_weights[static_cast<std::size_t>(i)];
  // Full fixed-size products (the unused columns of A_ are zero): no dynamic temporaries.
  const Eigen::Matrix<double, 6, 12> SA = S.asDiagonal() * A_;
  Eigen::Matrix<double, 12, 1> bias_weight =
      Eigen::Matrix<double, 12, 1>::Constant(config_.force_bias_weight);
  for (int i = 0; i < count; ++i) {
    const auto leg = static_cast<std::size_t>(stance_legs_[static_cast<std::size_t>(i)]);
    const double extra = reference.force_tracking_weight[leg];
    if (std::isfinite(extra) && extra > 0.0) bias_weight.segment<3>(3 * i).array() += extra;
  }
  H_.noalias() = A_.transpose() * SA;
  H_.diagonal() += bias_weight;
  g_.noalias() = -SA.transpose() * target;
  g_.array() -= bias_weight.array() * f_bias.array();

  // Warm start from the last active set when the stance legs did not change.
  bool same_stance = true;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    same_stance = same_stance && previous_stance_[static_cast<std::size_t>(leg)] ==
                                     reference.stance[static_cast<std::size_t>(leg)];
  }
  const std::span<const int> guess(warm_start_.data(),
                                   same_stance ? static_cast<std::size_t>(warm_start_size_) : 0u);
  const QpStatus status =
      solver_.Solve(H_.topLeftCorner(nv, nv), g_.head(nv), A_eq_.topLeftCorner(0, nv),
                    b_eq_.head(0), A_in_.topLeftCorner(ni, nv), b_in_.head(ni), guess);
  output_.qp_status = status;
  output_.qp_iterations = solver_.iterations();
  previous_stance_ = reference.stance;
  if (status != QpStatus::kOk) {
    warm_start_size_ = 0;
    return false;
  }
  const std::span<const int> active = solver_.active_set();
  warm_start_size_ = static_cast<int>(active.size());
  std::copy(active.begin(), active.end(), warm_start_.begin());
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  x.head(nv) = solver_.x();
  for (int i = 0; i < count; ++i) {
    output_.f_WF[static_cast<std::size_t>(stance_legs_[static_cast<std::size_t>(i)])] =
        x.segment<3>(3 * i);
  }
  output_.wrench_achieved_W = A_ * x;
  return true;
}

const WbcOutput& WholeBodyController::Update(const estimation::EstimatedState& state,
                                             const WbcReference& reference) {
  model::Configuration config{state.base.X_WB, state.q};
  model::CalcForwardKinematics(model_, config, &data_);
  model::CalcFootJacobians(model_, config, &data_);
  model::CalcCenterOfMass(model_, &data_);
  h_ = model::CalcNonlinearEffects(model_, config, state.base.v, g_W_, &data_);
  estimation::CalcContactJacobians(model_, data_, state.surface_normal_W, &J_WC_);

  CalcDesiredWrench(state, reference);
  const std::array<model::Vector3, model::kNumLegs> previous_forces = output_.f_WF;
  if (!DistributeForces(state, reference)) {
    // Keep the last good forces on legs that still stand, so that one failed solve is a hiccup.
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      const auto k = static_cast<std::size_t>(leg);
      output_.f_WF[k] = reference.stance[k] ? previous_forces[k] : model::Vector3::Zero();
    }
  }

  const model::Matrix3& R_WB = state.base.X_WB.linear();
  const model::Vector18& v = state.base.v;
  output_.saturated_joints = 0;
  output_.released_stance_feet = 0;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    const int first = model::kJointsPerLeg * leg;
    const auto J_leg = data_.J_WF[k].block<3, 3>(0, 6 + first);
    model::Vector3 tau_leg = h_.segment<3>(6 + first);
    const model::Vector3 v_WF = data_.J_WF[k] * v;
    if (reference.stance[k] && v_WF.norm() > config_.stance_release_speed_mps) {
      // A stance foot this fast has lost its ground; pushing on would accelerate the leg into
      // the gap within a few cycles (past its joint velocity limit). It is braked instead.
      ++output_.released_stance_feet;
      tau_leg.noalias() -= J_leg.transpose() * ApplyBaseGains(R_WB, config_.kd_swing, v_WF);
    } else if (reference.stance[k]) {
      // The ground pushes at the contact point, a foot radius below the foot centre.
      tau_leg.noalias() -= J_WC_[k].block<3, 3>(0, 6 + first).transpose() * output_.f_WF[k];
    } else {
      const model::Vector3 f = ApplyBaseGains(R_WB, config_.kp_swing, reference.p_WF[k] - data_.p_WF[k]) +
                               ApplyBaseGains(R_WB, config_.kd_swing, reference.v_WF[k] - v_WF);
      tau_leg.noalias() += J_leg.transpose() * f;
    }
    for (int j = 0; j < model::kJointsPerLeg; ++j) {
      const double limit = config_.torque_limit_fraction * model_.joint_limits(first + j).effort;
      const double clamped = std::clamp(tau_leg[j], -limit, limit);
      if (clamped != tau_leg[j]) ++output_.saturated_joints;
      output_.tau[first + j] = std::isfinite(clamped) ? clamped : 0.0;
    }
  }
  return output_;
}

}  // namespace surefoot::wbc
