// The probing walk in the simulator: surefootd's controller assembly (sim::DaemonController:
// RtCycle, Locomotion with the probing walker, the stride TO on the background slot) in
// lock-step with the ODE robot, on rigid ground, on the plank field, and map-aided before a
// missing plank (the simulated elevation map fed as surefoot-sim run --map feeds it, the VFA on
// the planner thread). The figures are printed; the bounds are the outcome asserted.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "probing/probing_types.h"
#include "sim/daemon_controller.h"
#include "sim/elevation_map.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "tests/sim/sim_test_util.h"

namespace surefoot::sim {
namespace {

using probing::LegPhase;
using probing::ProbeReport;
using probing::ProbeVerdict;

// A scenario's world with the daemon's controller walking it (probing from `walk_start_s`).
class ProbingSimRig {
 public:
  ProbingSimRig(const char* scenario_file, std::uint64_t seed, StartPose start, double walk_start_s,
                bool probe = true, bool use_map = false)
      : scenario_(LoadScenario(std::string(SUREFOOT_SOURCE_DIR) + "/" + scenario_file)),
        sim_(testing::Aliengo(), DefaultSimConfig(), scenario_.terrain, start,
             model::Vector12(testing::RobotConfig().nominal_stance.data()), seed),
        controller_(testing::Aliengo(), testing::RobotConfig(), testing::ControllerConfig(), 9.81,
                    daemon::DaemonConfig{}, Walk(walk_start_s, probe, use_map)) {
    // A map-aided walk is fed the ray caster's map, as the runner feeds a probe-map run.
    if (use_map) mapper_.emplace(sim_.terrain(), scenario_.elevation_map, ElevationMapSeed(seed));
    SimHardware& hw = sim_.hardware();
    EXPECT_EQ(hw.Init(), hal::TransitionStatus::kOk);
    EXPECT_EQ(hw.Configure(), hal::TransitionStatus::kOk);
    hw.Read(&state_);
    controller_.Reset(state_);
    EXPECT_EQ(hw.Activate(), hal::TransitionStatus::kOk);
    columns_ = controller_.TelemetryColumnNames();
    values_.assign(columns_.size(), 0.0);
  }

  static ScenarioWalk Walk(double start_s, bool probe, bool use_map) {
    ScenarioWalk walk;
    walk.start = std::chrono::nanoseconds(static_cast<std::int64_t>(start_s * 1e9));
    walk.probe = probe;
    walk.use_map = use_map;
    return walk;
  }

  // One 4 ms control cycle (physics at 1 kHz).
  void Cycle() {
    sim_.hardware().Read(&state_);
    const model::Isometry3& X_WB = sim_.robot().truth().X_WB;
    if (mapper_ && mapper_->Update(state_.stamp, X_WB)) {
      controller_.ObserveElevationMap(mapper_->map(), X_WB, scenario_.elevation_map.noise_stddev);
    }
    controller_.Step(state_.stamp, state_, &command_);
    sim_.hardware().Write(command_);
    for (int k = 0; k < 4; ++k) sim_.Step();
    controller_.CalcTelemetry(values_.data());
  }

  // Runs until `done` or `seconds` of simulated time; returns whether `done` held.
  template <typename Predicate>
  bool RunUntil(Predicate done, double seconds) {
    const auto cycles = static_cast<long>(seconds * 250.0);
    for (long c = 0; c < cycles; ++c) {
      Cycle();
      Track();
      if (done()) return true;
    }
    return false;
  }

  double Column(const char* name) const {
    const auto it = std::find(columns_.begin(), columns_.end(), name);
    return values_[static_cast<std::size_t>(it - columns_.begin())];
  }

  // Falls and the smallest CoM margin to the polygon of the non-probing legs while a foot is
  // probed (the controller's estimate).
  void Track() {
    const model::Isometry3& X = sim_.robot().truth().X_WB;
    min_height_ = std::min(min_height_, X.translation().z());
    max_tilt_ = std::max(max_tilt_, std::acos(std::clamp(X.linear()(2, 2), -1.0, 1.0)));
    const int leg = static_cast<int>(Column("ctl_probing_leg"));
    if (leg >= 0) {
      const auto phase = static_cast<LegPhase>(static_cast<int>(Column(("ctl_phase_" + std::string(model::LegName(leg))).c_str())));
      if (phase == LegPhase::kProbe || phase == LegPhase::kProbeAround) {
        min_probe_margin_ = std::min(min_probe_margin_, Column("ctl_sp_margin"));
      }
    }
  }

  double time() const { return std::chrono::duration<double>(sim_.world().time()).count(); }
  DaemonController& controller() { return controller_; }
  Simulation& sim() { return sim_; }
  double min_height() const { return min_height_; }
  double max_tilt() const { return max_tilt_; }
  double min_probe_margin() const { return min_probe_margin_; }

 private:
  Scenario scenario_;
  Simulation sim_;
  DaemonController controller_;
  std::optional<ElevationMapper> mapper_;
  hal::RobotState state_;
  hal::RobotCommand command_;
  std::vector<std::string> columns_;
  std::vector<double> values_;
  double min_height_ = 1.0;
  double max_tilt_ = 0.0;
  double min_probe_margin_ = 1.0;
};

// Force tracking over the reports: per hold, the estimated force the probe reports (averaged over
// the hold's second half) against the commanded envelope force.
struct Tracking {
  std::vector<double> errors;  // |f_est - f_cmd|, N
  std::vector<double> relative;  // |f_est - f_cmd| / |f_cmd|
};

Tracking TrackingOf(const std::vector<ProbeReport>& reports) {
  Tracking t;
  for (const ProbeReport& r : reports) {
    for (int i = 0; i < r.forces_applied; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double e = (r.applied_W[k] - r.envelope_W[k]).norm();
      t.errors.push_back(e);
      t.relative.push_back(e / std::max(1.0, r.envelope_W[k].norm()));
    }
  }
  std::sort(t.errors.begin(), t.errors.end());
  std::sort(t.relative.begin(), t.relative.end());
  return t;
}

TEST(ProbingSimTest, RigidGroundStrideEveryProbeSafe) {
  ProbingSimRig rig("config/scenarios/flat.yaml", 3, StartPose{}, 3.0);
  const double x0 = rig.sim().robot().truth().X_WB.translation().x();
  const std::array<model::Vector3, 4> feet0 = rig.sim().robot().truth().p_WF;
  // One stride: four leg turns, each probing its foothold and the four points around it.
  ASSERT_TRUE(rig.RunUntil([&] { return rig.controller().locomotion().probing_walker().machine().status().strides >= 1; }, 80.0))
      << "probes so far: " << rig.controller().probe_reports().size();
  // Stop, and let the base settle over the four feet.
  daemon::ValidatedCommand stop;
  stop.kind = daemon::CommandKind::kStop;
  rig.controller().Command(stop);
  ASSERT_TRUE(rig.RunUntil([&] { return rig.controller().state().mode != daemon::ControlMode::kWalking; }, 10.0));
  rig.RunUntil([] { return false; }, 2.0);
  const std::vector<ProbeReport>& reports = rig.controller().probe_reports();
  int safe = 0;
  for (const ProbeReport& r : reports) safe += r.verdict == ProbeVerdict::kSafe ? 1 : 0;
  const Tracking tracking = TrackingOf(reports);
  const RobotTruth& truth = rig.sim().robot().truth();
  const double dx = truth.X_WB.translation().x() - x0;
  double min_step = 1.0;
  for (int l = 0; l < 4; ++l) {
    const auto k = static_cast<std::size_t>(l);
    min_step = std::min(min_step, truth.p_WF[k].x() - feet0[k].x());
  }
  std::printf("rigid ground, one stride in %.1f s: %zu probes, %d safe; force error per hold "
              "median %.1f N (%.0f %%), worst %.1f N (%.0f %%); min CoM margin while probing "
              "%.1f mm; base moved %.1f mm, shortest step %.1f mm; min height %.3f m, max tilt %.3f rad\n",
              rig.time(), reports.size(), safe, tracking.errors[tracking.errors.size() / 2],
              100 * tracking.relative[tracking.relative.size() / 2], tracking.errors.back(),
              100 * tracking.relative.back(), 1e3 * rig.min_probe_margin(), 1e3 * dx,
              1e3 * min_step, rig.min_height(), rig.max_tilt());
  // Where the time goes: per phase, summed over the legs.
  std::array<double, probing::kNumLegPhases> in_phase{};
  std::array<double, probing::kNumLegs> since{};
  std::array<LegPhase, probing::kNumLegs> current{};
  for (const probing::Event& e : rig.controller().events()) {
    if (e.kind != probing::EventKind::kPhaseChanged) continue;
    const auto l = static_cast<std::size_t>(e.leg);
    if (current[l] != LegPhase::kStance) in_phase[static_cast<std::size_t>(current[l])] += e.t_s - since[l];
    current[l] = e.to;
    since[l] = e.t_s;
  }
  for (const ProbeReport& r : reports) {
    std::printf("  t %.2f leg %d att %d pt %d target (%.3f %.3f %.3f) contact (%.3f %.3f %.3f) disp %.1f mm fz %.0f..%.0f applied fz %.0f\n", r.t_s, r.leg, r.attempt, r.point,
                r.p_target_WF.x(), r.p_target_WF.y(), r.p_target_WF.z(), r.p_WF.x(), r.p_WF.y(), r.p_WF.z(), 1e3 * r.displacement_m, r.envelope_W[0].z(), r.envelope_W[5].z(), r.applied_W[5].z());
  }
  for (int l = 0; l < 4; ++l) std::printf("  foot %d truth (%.3f %.3f %.3f)\n", l, truth.p_WF[static_cast<std::size_t>(l)].x(), truth.p_WF[static_cast<std::size_t>(l)].y(), truth.p_WF[static_cast<std::size_t>(l)].z());
  std::printf("  base truth (%.3f %.3f %.3f)\n", truth.X_WB.translation().x(), truth.X_WB.translation().y(), truth.X_WB.translation().z());
  std::printf("time per phase over the stride:");
  for (int p = 1; p < probing::kNumLegPhases; ++p) {
    std::printf(" %s %.1f s", std::string(probing::ToString(static_cast<LegPhase>(p))).c_str(), in_phase[static_cast<std::size_t>(p)]);
  }
  std::printf("\n");
  EXPECT_EQ(reports.size(), 20u);
  EXPECT_EQ(safe, static_cast<int>(reports.size()));  // no false collapse
  EXPECT_GT(rig.min_probe_margin(), 0.0);             // the CoM stayed inside the polygon
  // The force reaches the ground (issue 11, point 3). Measured: median 1 %, worst 8 % (the
  // reports of the samples at each hold's end, before they were averaged over the hold: 9 % and
  // 40 %, the heaviest hold read as the foot was released).
  EXPECT_LT(tracking.relative[tracking.relative.size() / 2], 0.05);
  EXPECT_LT(tracking.relative.back(), 0.15);
  EXPECT_NEAR(dx, 0.10, 0.03);        // a stride's target distance
  EXPECT_GT(min_step, 0.07);
  EXPECT_GT(rig.min_height(), 0.3);
  EXPECT_LT(rig.max_tilt(), 0.2);
}

// On a plank's unsupported end (tests/probing/plank_end.yaml: slack, soft springs, so the plank
// tilts to its stop under any stride's envelope): FL's foothold collapses under the first hold
// of its first probe, the collapse is reported (more than 3 cm, on the plank, before any
// probe-around point), the leg goes up (LEG_UP), the next alternative is probed, and the walk
// ends with the robot standing. Before the MPC took more than one iteration after a plan change
// (mpc.sqp_iterations_on_replan), the plan's forces swung between -450 and +380 N after the
// collapse, the base rolled 0.58 rad, RR lifted off the deck and the machine took that for a
// stance collapse: both feet went back and no alternative was probed.
TEST(ProbingSimTest, PlankEndCollapseIsDetectedOnTheFirstHoldAndTheLegLifts) {
  ProbingSimRig rig("tests/probing/plank_end.yaml", 1, StartPose{0.74, 0.0, 0.0}, 3.0);
  constexpr int kFl = 1;
  auto fl_leg_up = [&] {
    for (const probing::Event& e : rig.controller().events()) {
      if (e.kind == probing::EventKind::kPhaseChanged && e.leg == kFl &&
          e.to == LegPhase::kLegUp) {
        return true;
      }
    }
    return false;
  };
  ASSERT_TRUE(rig.RunUntil(fl_leg_up, 40.0))
      << "probes so far: " << rig.controller().probe_reports().size();
  // Then the walk ends (whatever the reason, printed below) and the robot stands.
  ASSERT_TRUE(rig.RunUntil(
      [&] { return rig.controller().state().mode != daemon::ControlMode::kWalking; }, 60.0));
  rig.RunUntil([] { return false; }, 5.0);

  std::vector<ProbeReport> fl;
  for (const ProbeReport& r : rig.controller().probe_reports()) {
    std::printf("t %.2f leg %d attempt %d point %d contact (%.3f %.3f %.3f) displacement %.1f mm "
                "verdict %s\n",
                r.t_s, r.leg, r.attempt, r.point, r.p_WF.x(), r.p_WF.y(), r.p_WF.z(),
                1e3 * r.displacement_m, std::string(probing::ToString(r.verdict)).c_str());
    if (r.leg == kFl) fl.push_back(r);
  }
  for (const probing::Event& e : rig.controller().events()) {
    if (e.kind == probing::EventKind::kPhaseChanged) continue;
    std::printf("t %.2f event %s leg %d (%s)\n", e.t_s,
                std::string(probing::ToString(e.kind)).c_str(), e.leg,
                std::string(probing::ToString(e.reason)).c_str());
  }
  std::printf("min base height %.3f m, max tilt %.3f rad\n", rig.min_height(), rig.max_tilt());
  // FL's first probe on the plank: collapsed at point 0 of attempt 0, more than 3 cm, and it was
  // the first thing FL reported (no false "safe" before it).
  ASSERT_FALSE(fl.empty());
  EXPECT_EQ(fl[0].attempt, 0);
  EXPECT_EQ(fl[0].point, 0);
  EXPECT_EQ(fl[0].verdict, ProbeVerdict::kCollapsed);
  EXPECT_GT(fl[0].displacement_m, 0.03);
  // On the plank (controller frame: the start's base at x = 0 is x = 0.74 in W; the row
  // begins at 1.0 in W).
  EXPECT_GT(fl[0].p_WF.x(), 1.0 - 0.74);
  int collapses = 0;
  for (const probing::Event& e : rig.controller().events()) {
    collapses += e.kind == probing::EventKind::kCollapseDetected && e.leg == kFl ? 1 : 0;
  }
  int collapsed_reports = 0;
  for (const ProbeReport& r : fl) {
    collapsed_reports += r.verdict == ProbeVerdict::kCollapsed ? 1 : 0;
  }
  EXPECT_GE(collapses, 1);
  EXPECT_EQ(collapses, collapsed_reports);  // one event per collapsed probe, none counted twice
  // Then FL's next alternative was probed (the paper's II-D), and no stance foot was taken to
  // have given way.
  bool alternative = false;
  for (const ProbeReport& r : fl) alternative = alternative || r.attempt == 1;
  EXPECT_TRUE(alternative);
  int stance_collapses = 0;
  for (const probing::Event& e : rig.controller().events()) {
    stance_collapses += e.kind == probing::EventKind::kStanceCollapse ? 1 : 0;
  }
  EXPECT_EQ(stance_collapses, 0);
  // It did not fall (sim/run_judge.h: base below 0.15 m or tilted past 60 deg), and the base's
  // tilt stayed moderate: 0.21 rad measured (0.58 with one iteration after the collapse).
  EXPECT_GT(rig.min_height(), 0.3);
  EXPECT_LT(rig.max_tilt(), 0.35);
}

// Map-aided before a missing plank (tests/probing/hole_ahead.yaml): FL's reference foothold of its
// first turn lies in the hole; the VFA on the planner thread moves it onto the deck, the TO plans
// there, and every point FL is sent to and touches down on is on the deck, none in the hole. The
// walk's footholds are in the controller's frame, whose origin is the base's start (x = 0.70 in
// W): ground truth is asked at the point shifted by it.
TEST(ProbingSimTest, AMapAidedTurnBeforeAMissingPlankKeepsTheFootOutOfTheHole) {
  constexpr double kStartX = 0.70;
  ProbingSimRig rig("tests/probing/hole_ahead.yaml", 1, StartPose{kStartX, 0.0, 0.0}, 3.0,
                    /*probe=*/true, /*use_map=*/true);
  constexpr int kFl = 1;
  const Terrain& terrain = rig.sim().terrain();
  // The hole: row 0's left plank, x 1.0 to 1.25, y 0.0025 to 0.2025 in W (its floor the ground).
  auto in_hole = [](const model::Vector3& p_W) {
    return p_W.x() > 1.0 && p_W.x() < 1.25 && p_W.y() > 0.0025 && p_W.y() < 0.2025;
  };
  auto world = [](const model::Vector3& p) {
    return model::Vector3(p.x() + kStartX, p.y(), p.z());
  };
  auto fl_turn_done = [&] {
    int fl = 0;
    for (const ProbeReport& r : rig.controller().probe_reports()) fl += r.leg == kFl ? 1 : 0;
    return fl >= 5;  // the foothold and the four points around it
  };
  ASSERT_TRUE(rig.RunUntil(fl_turn_done, 60.0))
      << "probes so far: " << rig.controller().probe_reports().size();

  // FL's first request: its reference in the hole, adapted onto the deck with a safe region.
  const DaemonController::FootholdRecord* first = nullptr;
  for (const DaemonController::FootholdRecord& f : rig.controller().foothold_records()) {
    std::printf("t %.2f leg %d vfa %s reference W (%.3f %.3f %.3f) -> (%.3f %.3f %.3f)%s\n",
                f.t_s, f.leg, std::string(terrain::ToString(f.status)).c_str(),
                world(f.p_ref_W).x(), world(f.p_ref_W).y(), world(f.p_ref_W).z(),
                world(f.p_W).x(), world(f.p_W).y(), world(f.p_W).z(),
                f.has_region ? ", region" : "");
    if (f.leg == kFl && first == nullptr) first = &f;
  }
  ASSERT_NE(first, nullptr);
  EXPECT_TRUE(in_hole(world(first->p_ref_W))) << world(first->p_ref_W).transpose();
  EXPECT_EQ(first->status, terrain::AdaptStatus::kAdapted);
  EXPECT_TRUE(first->has_region);
  EXPECT_FALSE(in_hole(world(first->p_W))) << world(first->p_W).transpose();
  EXPECT_LT(world(first->p_W).x(), 0.995);  // on the deck (it ends a gap before the field)

  // Every point FL was sent to, and touched down on, lies on the deck's top (ground truth), and
  // each held.
  int fl_reports = 0;
  for (const ProbeReport& r : rig.controller().probe_reports()) {
    std::printf("t %.2f leg %d attempt %d point %d target W (%.3f %.3f) contact W (%.3f %.3f "
                "%.3f) displacement %.1f mm verdict %s\n",
                r.t_s, r.leg, r.attempt, r.point, world(r.p_target_WF).x(),
                world(r.p_target_WF).y(), world(r.p_WF).x(), world(r.p_WF).y(),
                world(r.p_WF).z(), 1e3 * r.displacement_m,
                std::string(probing::ToString(r.verdict)).c_str());
    if (r.leg != kFl) continue;
    ++fl_reports;
    const model::Vector3 target = world(r.p_target_WF);
    const model::Vector3 contact = world(r.p_WF);
    EXPECT_FALSE(in_hole(target)) << target.transpose();
    EXPECT_FALSE(in_hole(contact)) << contact.transpose();
    EXPECT_NEAR(terrain.NominalHeightAt(contact.x(), contact.y()), 0.12, 1e-6)
        << contact.transpose();
    EXPECT_EQ(r.verdict, ProbeVerdict::kSafe);
  }
  EXPECT_EQ(fl_reports, 5);
  std::printf("min base height %.3f m, max tilt %.3f rad\n", rig.min_height(), rig.max_tilt());
  EXPECT_GT(rig.min_height(), 0.3);
  EXPECT_LT(rig.max_tilt(), 0.2);
}

}  // namespace
}  // namespace surefoot::sim
