#pragma once
// The walk tests' fixture: the WBC rig of tests/integration (flat ground, the shipped configs,
// stand-up then WBC at 250 Hz over the 1 kHz world) with the MPC in lock-step: CrawlWalker::Step
// at 100 Hz of simulated time from the estimate, each solution applied one MPC period after its
// solve (docs/architecture.md: the lock-step scheduler applies a plan after its latency), and the
// WBC in track mode on MakeTrackingReference. Ground truth only judges.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "mpc/ocp/centroidal_model.h"
#include "mpc/walk/crawl_walker.h"
#include "tests/integration/wbc_sim_rig.h"
#include "wbc/policy_reference.h"

namespace surefoot::walk::testing {

using wbc::testing::Aliengo;

inline double Seconds(std::chrono::nanoseconds t) { return std::chrono::duration<double>(t).count(); }

/// One swing as the ground truth saw it.
struct SwingRecord {
  int leg = 0;
  double t_liftoff = 0.0;
  double t_touchdown = 0.0;
  model::Vector3 planned_step = model::Vector3::Zero();  // target minus start, estimator frame
  model::Vector3 p_true_liftoff = model::Vector3::Zero();
  model::Vector3 p_true_touchdown = model::Vector3::Zero();
  bool landed = false;
  /// Horizontal error of the true step against the planned step, m.
  double StepError() const { return (p_true_touchdown - p_true_liftoff - planned_step).head<2>().norm(); }
};

class WalkRig {
 public:
  static constexpr double kMpcPeriod = 0.01;  // 100 Hz
  static constexpr double kLatency = 0.01;    // one MPC period

  explicit WalkRig(std::uint64_t seed)
      : config_(wbc::testing::TestControllerConfig()),
        rig_(seed, config_),
        model_(Aliengo(), model::NominalStanceJoints()),
        walker_(model_, config_.controller.mpc, config_.controller.gait) {}

  /// Stand-up, WBC stand, then the MPC's standing plan tracked for `settle_s`.
  void StartTracking(double settle_s = 1.0) {
    rig_.RunUntilWbc(1.0);
    const estimation::EstimatedState& est = rig_.controller().estimate();
    const double t = Seconds(est.stamp);
    walker_.Stand(t, wbc::CalcCentroidalState(model_, est));
    walker_.WarmUp(t, wbc::CalcCentroidalState(model_, est), 10);
    applied_ = walker_.solution();
    pending_ = walker_.solution();
    next_mpc_ = t + kMpcPeriod;
    wbc::WbcReference reference;
    wbc::MakeTrackingReference(model_, applied_, t, &reference);
    rig_.controller().modes().SetTrackingReference(reference);
    EXPECT_TRUE(rig_.controller().modes().RequestTrack());
    Run(settle_s);
  }

  /// As the daemon starts a walk: from the WBC's stand, Walk on a cold solver (no standing plan,
  /// no warm-up), its first real-time iteration tracked at once.
  void StartWalkingCold(const Eigen::Vector2d& direction) {
    rig_.RunUntilWbc(1.0);
    const estimation::EstimatedState& est = rig_.controller().estimate();
    const double t = Seconds(est.stamp);
    const mpc::StateVector x0 = wbc::CalcCentroidalState(model_, est);
    walker_.Walk(t, x0, direction);
    walker_.Step(t, x0);
    applied_ = walker_.solution();
    pending_ = walker_.solution();
    next_mpc_ = t + kMpcPeriod;
    wbc::WbcReference reference;
    wbc::MakeTrackingReference(model_, applied_, t, &reference);
    rig_.controller().modes().SetTrackingReference(reference);
    EXPECT_TRUE(rig_.controller().modes().RequestTrack());
  }

  /// One WBC cycle with the MPC when due.
  void Cycle() {
    const estimation::EstimatedState& est = rig_.controller().estimate();
    const double t_est = Seconds(est.stamp);
    const double t = Seconds(rig_.world().time());
    if (t >= pending_.t_solved + kLatency && pending_.sequence != applied_.sequence) applied_ = pending_;
    if (t_est + 1e-9 >= next_mpc_) {
      next_mpc_ += kMpcPeriod;
      const auto begin = std::chrono::steady_clock::now();
      const mpc::SqpStatus status = walker_.Step(t_est, wbc::CalcCentroidalState(model_, est));
      solve_ms_.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count());
      if (!mpc::IsUsable(status)) ++unusable_;
      pending_ = walker_.solution();
    }
    wbc::MakeTrackingReference(model_, applied_, t, tracking_, &est, &reference_);
    rig_.controller().modes().SetTrackingReference(reference_);
    rig_.Cycle();
    Record(t);
  }

  void Run(double seconds, const std::function<void()>& each = {}) {
    const long n = std::lround(seconds * 250.0);
    for (long i = 0; i < n; ++i) {
      Cycle();
      if (each) each();
    }
  }

  /// Margin of the true CoM in the true support triangle of the legs the applied plan has in
  /// stance (a large value when all four stand).
  double SwingComMargin() {
    const mpc::ContactFlags c = applied_.plan.schedule.ContactsAt(Seconds(rig_.world().time()));
    for (int leg = 0; leg < 4; ++leg) {
      if (!c[static_cast<std::size_t>(leg)]) return rig_.TrueSupportMargin(leg);
    }
    return 1.0;
  }

  double Median(std::vector<double> v) const {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
  void PrintSolveTimes() const {
    const double max = solve_ms_.empty() ? 0.0 : *std::max_element(solve_ms_.begin(), solve_ms_.end());
    std::printf("MPC Step: %zu calls, median %.2f ms, max %.2f ms, %d unusable\n", solve_ms_.size(),
                Median(solve_ms_), max, unusable_);
  }

  wbc::testing::WbcSimRig& rig() { return rig_; }
  mpc::CrawlWalker& walker() { return walker_; }
  const mpc::CentroidalModel& model() const { return model_; }
  const mpc::MpcSolution& applied() const { return applied_; }
  const std::vector<SwingRecord>& swings() const { return swings_; }
  wbc::TrackingReferenceSettings& tracking() { return tracking_; }
  int unusable() const { return unusable_; }
  const config::ControllerConfig& controller_config() const { return config_.controller; }

 private:
  // Swings of the applied plan, with the true foot at lift-off and 0.1 s after touch-down.
  void Record(double t) {
    const mpc::Plan& plan = applied_.plan;
    for (int i = 0; i < plan.schedule.num_swings(); ++i) {
      const mpc::SwingPhase& s = plan.schedule.swing(i);
      if (t < s.t_liftoff) continue;
      auto it = std::find_if(swings_.begin(), swings_.end(), [&](const SwingRecord& r) {
        return r.leg == s.leg && std::abs(r.t_liftoff - s.t_liftoff) < 1e-6;
      });
      if (it == swings_.end()) {
        SwingRecord r;
        r.leg = s.leg;
        r.t_liftoff = s.t_liftoff;
        r.t_touchdown = s.t_touchdown;
        r.p_true_liftoff = rig_.truth().p_WF[static_cast<std::size_t>(s.leg)];
        swings_.push_back(r);
        it = swings_.end() - 1;
      }
      // The plan's step of this swing (its latest version).
      it->planned_step = plan.touchdowns[static_cast<std::size_t>(i)].p_WF - plan.FindSwingStart(i);
    }
    for (SwingRecord& r : swings_) {
      if (!r.landed && t >= r.t_touchdown + 0.1) {
        r.p_true_touchdown = rig_.truth().p_WF[static_cast<std::size_t>(r.leg)];
        r.landed = true;
      }
    }
  }

  sim::WbcControllerConfig config_;
  wbc::testing::WbcSimRig rig_;
  mpc::CentroidalModel model_;
  mpc::CrawlWalker walker_;
  mpc::MpcSolution applied_;
  mpc::MpcSolution pending_;
  wbc::WbcReference reference_;
  wbc::TrackingReferenceSettings tracking_;
  double next_mpc_ = 0.0;
  std::vector<double> solve_ms_;
  int unusable_ = 0;
  std::vector<SwingRecord> swings_;
};

}  // namespace surefoot::walk::testing
