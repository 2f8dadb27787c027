#include "sim/sim_map_feed.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace surefoot::sim {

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
    if (!odometry_(&X_WB_at_start_)) {
      mapper_.CancelSweep();
      skipped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
  }
  if (!mapper_.ContinueSweep(rows_per_step_)) return;
  ToControllerMap(mapper_.map(), mapper_.sweep_pose(), X_WB_at_start_,
                  mapper_.settings().noise_stddev, frame_,
                  published_.load(std::memory_order_relaxed) + 1, &sink_.BeginWrite());
  sink_.Publish();
  published_.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace surefoot::sim
