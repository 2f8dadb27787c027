#include "daemon/foothold_adapter.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "mpc/ocp/centroidal_model.h"

namespace surefoot::daemon {

terrain::VfaSettings MakeVfaSettings(const config::ControllerConfig& config,
                                     const model::RobotModel& model) {
  const config::VfaConfig& v = config.terrain.vfa;
  terrain::VfaSettings s;
  s.enabled = v.enabled;
  s.max_map_age_s = config.terrain.map.max_age_s;
  s.window_cells = v.window_cells;
  s.max_height_stddev_m = v.max_height_stddev_m;
  s.edge_radius_m = v.edge_radius_m;
  s.edge_height_m = v.edge_height_m;
  s.roughness_radius_m = v.roughness_radius_m;
  s.max_roughness_m = v.max_roughness_m;
  s.max_slope_rad = v.max_slope_rad;
  s.min_leg_extension_m = v.min_leg_extension_m;
  s.max_leg_extension_m = config.probing.max_leg_extension_m;
  s.shin_radius_m = v.shin_radius_m;
  s.swing_tolerance_m = v.swing_tolerance_m;
  s.step_height_m = config.gait.step_height_m;
  s.foot_radius_m = model.foot_radius();
  s.legs = terrain::MakeVfaLegs(model);
  terrain::ValidateVfaSettings(s);
  return s;
}

void ApplyToTouchdown(const terrain::FootholdAdaptation& adaptation, mpc::TouchdownTarget* target) {
  target->p_WF = adaptation.p_W;
  target->has_region = adaptation.has_region;
  if (!adaptation.has_region) return;
  target->normal_W = adaptation.region.normal_W;
  target->region.A = adaptation.region.A;
  target->region.b = adaptation.region.b;
}

FootholdAdapter::FootholdAdapter(const terrain::VfaSettings& settings, MapSource* maps, Log log)
    : settings_(settings), blind_(settings), maps_(maps), log_(std::move(log)) {
  blind_.enabled = false;
  if (!log_) {
    log_ = [](std::string_view line) {
      std::fprintf(stderr, "surefootd: vfa: %.*s\n", static_cast<int>(line.size()), line.data());
    };
  }
}

terrain::AdaptStatus FootholdAdapter::Adapt(std::span<const terrain::FootholdQuery> queries,
                                            bool use_map, std::chrono::nanoseconds now,
                                            std::span<terrain::FootholdAdaptation> out) {
  const terrain::ElevationMap* map = maps_ != nullptr ? maps_->Latest() : nullptr;
  terrain::AdaptAll(map, use_map ? settings_ : blind_, queries, now, out);
  terrain::AdaptStatus overall = terrain::AdaptStatus::kAdapted;
  for (std::size_t k = 0; k < queries.size() && k < out.size(); ++k) {
    const terrain::AdaptStatus status = out[k].status;
    ++counts_[static_cast<std::size_t>(status)];
    if (overall == terrain::AdaptStatus::kAdapted) overall = status;
  }
  if (!reported_ || overall != status_) {
    std::ostringstream line;
    switch (overall) {
      case terrain::AdaptStatus::kAdapted:
        line << "footholds adapted on elevation map #" << (map != nullptr ? map->sequence : 0);
        break;
      case terrain::AdaptStatus::kDisabled:
        line << (use_map ? "the VFA is disabled (terrain.vfa.enabled)" : "blind walk")
             << ": footholds not adapted, no safe regions";
        break;
      case terrain::AdaptStatus::kNoMap:
        line << "no elevation map: the safe regions are the whole plane";
        break;
      case terrain::AdaptStatus::kMapTooOld:
        line << "the latest elevation map is "
             << (map != nullptr ? terrain::MapAgeSeconds(*map, now) : 0.0) << " s old (at most "
             << settings_.max_map_age_s << " s): the safe regions are the whole plane";
        break;
      default:
        line << "a reference foothold not adapted (" << terrain::ToString(overall)
             << "): its safe region is the whole plane";
        break;
    }
    log_(line.str());
    reported_ = true;
  }
  status_ = overall;
  return overall;
}

terrain::AdaptStatus FootholdAdapter::AdaptPlan(bool use_map, std::chrono::nanoseconds now,
                                                mpc::Plan* plan) {
  const mpc::ModeSchedule& schedule = plan->schedule;
  stride_swings_ = std::min(schedule.num_swings(), kMaxStrideSwings);
  for (int sw = 0; sw < stride_swings_; ++sw) {
    const mpc::SwingPhase& swing = schedule.swing(sw);
    terrain::FootholdQuery& q = stride_queries_[static_cast<std::size_t>(sw)];
    q.leg = swing.leg;
    q.p_ref_W = plan->touchdowns[static_cast<std::size_t>(sw)].p_WF;
    q.p_liftoff_W = plan->FindSwingStart(sw);
    // The base where the plan has it at the touch-down: linear from base_begin to base_end.
    const double span = plan->t_base_end - plan->t_base_begin;
    const double s =
        span > 0.0 ? std::clamp((swing.t_touchdown - plan->t_base_begin) / span, 0.0, 1.0) : 1.0;
    const mpc::Vector6 pose = plan->base_begin + s * (plan->base_end - plan->base_begin);
    q.X_WB_touchdown = Eigen::Isometry3d::Identity();
    q.X_WB_touchdown.translation() = pose.head<3>();
    q.X_WB_touchdown.linear() = mpc::CalcRotationFromZyx(pose.tail<3>());
  }
  const auto n = static_cast<std::size_t>(stride_swings_);
  const terrain::AdaptStatus status =
      Adapt(std::span<const terrain::FootholdQuery>(stride_queries_.data(), n), use_map, now,
            std::span<terrain::FootholdAdaptation>(stride_out_.data(), n));
  for (std::size_t k = 0; k < n; ++k) {
    if (stride_out_[k].status != terrain::AdaptStatus::kAdapted) continue;
    ApplyToTouchdown(stride_out_[k], &plan->touchdowns[k]);
  }
  return status;
}

}  // namespace surefoot::daemon
