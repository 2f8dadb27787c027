#pragma once
// The in-simulator fixture of the WBC tests: a sim::Simulation on flat ground with the shipped
// config/sim.yaml, the robot placed at the nominal stance (feet touching), its SimHardware
// active, and the WbcController in lock-step at 250 Hz over the 1 kHz world. Ground truth is read
// for judging only; the controller never sees it.

#include <cmath>
#include <cstdint>
#include <functional>

#include <ode/ode.h>

#include "config/config_loader.h"
#include "model/algorithms.h"
#include "model/robot_model.h"
#include "model/support_polygon.h"
#include "sim/simulation.h"
#include "sim/wbc_controller.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/shipped_config.h"

namespace surefoot::wbc::testing {

using sim::WbcController;
using sim::WbcControllerConfig;

using surefoot::testing::Aliengo;

/// The shipped controller.yaml with a short stand-up (the robot starts at the stance already).
inline WbcControllerConfig TestControllerConfig() {
  WbcControllerConfig config;
  config.controller = surefoot::testing::ShippedControllerConfig();
  config.controller.stand_up.duration_s = 0.5;
  return config;
}

class WbcSimRig {
 public:
  static constexpr int kStepsPerCycle = 4;  // 1 kHz world, 250 Hz controller

  explicit WbcSimRig(std::uint64_t seed, const WbcControllerConfig& config = TestControllerConfig())
      : simulation_(Aliengo(), sim::LoadSimConfig(SUREFOOT_SOURCE_DIR "/config/sim.yaml"),
                    sim::TerrainSpec{}, sim::StartPose{}, model::NominalStanceJoints(), seed),
        controller_(Aliengo(), config), data_(Aliengo()) {
    hardware().Init();
    hardware().Configure();
    hardware().Activate();
    hardware().Read(&state_);
    controller_.Reset(state_);
  }

  /// One control cycle: Read, Step, Write, then four physics steps.
  void Cycle() {
    measured_truth_ = truth();
    hardware().Read(&state_);
    controller_.Step(state_.stamp, state_, &command_);
    hardware().Write(command_);
    for (int i = 0; i < kStepsPerCycle; ++i) simulation_.Step();
    ++cycles_;
  }
  /// Cycles for `seconds` of simulated time; `each` (if set) after every cycle.
  void Run(double seconds, const std::function<void()>& each = {}) {
    const long n = std::lround(seconds * 250.0);
    for (long i = 0; i < n; ++i) {
      Cycle();
      if (each) each();
    }
  }
  /// Cycles until the WBC has taken over, then `settle_s` more.
  void RunUntilWbc(double settle_s = 0.5) {
    while (!controller_.wbc_active() && cycles_ < 5000) Cycle();
    Run(settle_s);
  }

  /// A force on the trunk at its centre of mass (N, in W) for every coming physics step until
  /// cleared (zero).
  void SetTrunkForce(const model::Vector3& f_W) {
    trunk_force_ = f_W;
    if (trunk_hook_ == 0) {
      trunk_hook_ = world().AddPreStepHook([this](double) {
        if (trunk_force_.squaredNorm() > 0.0) {
          dBodyAddForce(simulation_.robot().body(0), trunk_force_.x(), trunk_force_.y(),
                        trunk_force_.z());
        }
      });
    }
  }

  /// The true centre of mass, in W.
  model::Vector3 TrueCom() {
    const sim::RobotTruth& truth = simulation_.robot().truth();
    model::Configuration config{truth.X_WB, truth.q};
    model::CalcForwardKinematics(Aliengo(), config, &data_);
    return model::CalcCenterOfMass(Aliengo(), &data_);
  }

  /// Margin (m) of the true CoM inside the triangle of the true feet other than `lifted`.
  double TrueSupportMargin(int lifted) {
    const sim::RobotTruth& truth = simulation_.robot().truth();
    model::Triangle2 triangle;
    std::size_t corner = 0;
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      if (leg != lifted) triangle[corner++] = truth.p_WF[static_cast<std::size_t>(leg)].head<2>();
    }
    return model::CalcSupportMargin(triangle, TrueCom().head<2>());
  }

  double weight() const {
    return simulation_.robot().total_mass() * simulation_.world().config().gravity_mps2;
  }
  /// The ground truth now (after the last cycle's physics steps).
  const sim::RobotTruth& truth() const { return simulation_.robot().truth(); }
  /// The ground truth the last cycle's measurement sampled: what its estimate is to match.
  const sim::RobotTruth& measured_truth() const { return measured_truth_; }
  WbcController& controller() { return controller_; }
  sim::World& world() { return simulation_.world(); }
  sim::SimHardware& hardware() { return simulation_.hardware(); }
  long cycles() const { return cycles_; }

  ~WbcSimRig() {
    if (trunk_hook_ != 0) world().RemoveHook(trunk_hook_);
  }

 private:
  sim::Simulation simulation_;
  WbcController controller_;
  model::RobotData data_;
  sim::RobotTruth measured_truth_;
  hal::RobotState state_;
  hal::RobotCommand command_;
  model::Vector3 trunk_force_ = model::Vector3::Zero();
  int trunk_hook_ = 0;
  long cycles_ = 0;
};

/// Roll, pitch, yaw of R (R = Rz(yaw) Ry(pitch) Rx(roll)).
inline model::Vector3 RollPitchYaw(const model::Matrix3& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(-std::clamp(R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace surefoot::wbc::testing
