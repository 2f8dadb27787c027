#include "sim/sim_map_feed.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace surefoot::sim {

void ToControllerMap(const HeightGrid& grid, const Eigen::Isometry3d& X_SimB,
                     const Eigen::Isometry3d& X_WB, double noise_stddev, std::string_view frame,
                     std::uint64_t sequence, terrain::ElevationMap* out) {
  const Eigen::Vector3d shift = X_WB.translation() - X_SimB.translation();
  const int cells = std::min(grid.rows * grid.cols, terrain::ElevationMap::kMaxCells);
  out->SetFrameName(frame);
  out->sequence = sequence;
  out->stamp = grid.stamp;
  out->origin_x = grid.origin_x + shift.x();
  out->origin_y = grid.origin_y + shift.y();
  out->resolution = grid.resolution;
  out->rows = cells == grid.rows * grid.cols ? grid.rows : 0;  // too large: an empty map
  out->cols = grid.cols;
  const auto variance = static_cast<float>(noise_stddev * noise_stddev);
  for (int k = 0; k < cells; ++k) {
    const double h = grid.heights[static_cast<std::size_t>(k)];
    const auto index = static_cast<std::size_t>(k);
    out->heights[index] = static_cast<float>(h + shift.z());
    out->variances[index] = std::isfinite(h) ? variance : std::numeric_limits<float>::quiet_NaN();
  }
}

SimMapFeed::SimMapFeed(Simulation& sim, const ElevationMapSettings& settings, std::uint64_t seed,
                       std::string frame, daemon::MapSource& sink, Odometry odometry)
    : sim_(sim),
      mapper_(sim.terrain(), settings, seed),
      frame_(std::move(frame)),
      sink_(sink),
      odometry_(std::move(odometry)) {
  // A sweep takes about 80 % of the period, so that it ends before the next is due.
  const double steps_per_period = 1.0 / (settings.rate_hz * sim.world().dt());
  rows_per_step_ = std::max(
      1, static_cast<int>(std::ceil(mapper_.map().rows / std::max(1.0, 0.8 * steps_per_period))));
  hook_ = sim_.world().AddPostStepHook([this](double) { OnStep(); });
}

SimMapFeed::~SimMapFeed() { sim_.world().RemoveHook(hook_); }

void SimMapFeed::OnStep() {
  if (!mapper_.sweeping()) {
    const Eigen::Isometry3d& X_SimB = sim_.robot().truth().X_WB;
    if (!mapper_.StartSweep(sim_.world().time(), X_SimB)) return;
    if (!odometry_(&X_WB_at_start_, &stamp_at_start_)) {
      mapper_.CancelSweep();
      skipped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
  }
  if (!mapper_.ContinueSweep(rows_per_step_)) return;
  terrain::ElevationMap& map = sink_.BeginWrite();
  ToControllerMap(mapper_.map(), mapper_.sweep_pose(), X_WB_at_start_,
                  mapper_.settings().noise_stddev, frame_,
                  published_.load(std::memory_order_relaxed) + 1, &map);
  map.stamp = stamp_at_start_;  // the controller's clock, which the VFA ages the map on
  sink_.Publish();
  published_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace surefoot::sim
