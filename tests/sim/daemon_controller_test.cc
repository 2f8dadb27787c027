// The daemon's controller assembly in lock-step on the ODE robot (sim/daemon_controller.h): it
// holds the nominal height, stands up from a crouch, and its gravity feed-forward is what the ODE
// robot really needs.

#include "sim/daemon_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "model/algorithms.h"
#include "sim/simulation.h"
#include "sim_test_util.h"

namespace surefoot::sim {
namespace {

using testing::Aliengo;

// A flat-ground simulation with the stand controller in lock-step at 250 Hz.
class StandRig {
 public:
  explicit StandRig(const model::Vector12& q_start)
      : sim_(Aliengo(), DefaultSimConfig(), TerrainSpec{}, StartPose{}, q_start, 11),
        controller_(Aliengo(), testing::RobotConfig(), testing::ControllerConfig(), 9.81) {
    SimHardware& hw = sim_.hardware();
    EXPECT_EQ(hw.Init(), hal::TransitionStatus::kOk);
    EXPECT_EQ(hw.Configure(), hal::TransitionStatus::kOk);
    hw.Read(&state_);
    controller_.Reset(state_);
    EXPECT_EQ(hw.Activate(), hal::TransitionStatus::kOk);
  }

  void Cycle() {
    sim_.hardware().Read(&state_);
    controller_.Step(state_.stamp, state_, &command_);
    sim_.hardware().Write(command_);
    for (int k = 0; k < 4; ++k) sim_.Step();
  }

  double height() const { return sim_.robot().truth().X_WB.translation().z(); }
  double tilt() const { return std::acos(sim_.robot().truth().X_WB.linear()(2, 2)); }
  Simulation& sim() { return sim_; }
  DaemonController& controller() { return controller_; }

 private:
  Simulation sim_;
  DaemonController controller_;
  hal::RobotState state_;
  hal::RobotCommand command_;
};

TEST(DaemonControllerTest, HoldsTheNominalHeightForTenSeconds) {
  StandRig rig(model::NominalStanceJoints());
  const double nominal = model::CalcStandingHeight(Aliengo(), model::NominalStanceJoints());
  double worst = 0.0;
  double worst_tilt = 0.0;
  for (int cycle = 0; cycle < 2500; ++cycle) {  // 10 s
    rig.Cycle();
    worst = std::max(worst, std::abs(rig.height() - nominal));
    worst_tilt = std::max(worst_tilt, rig.tilt());
  }
  std::printf(
      "stand: nominal trunk height %.4f m, final %.4f m, worst error over 10 s %.2f mm, "
      "worst tilt %.3f deg\n",
      nominal, rig.height(), 1e3 * worst, worst_tilt * 180.0 / std::numbers::pi);
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(worst_tilt, 0.02);
}

TEST(DaemonControllerTest, StandsUpFromACrouch) {
  model::Vector12 crouch;
  for (int leg = 0; leg < 4; ++leg) crouch.segment<3>(3 * leg) = model::Vector3(0.0, 1.2, -2.0);
  StandRig rig(crouch);
  const double start = rig.height();
  for (int cycle = 0; cycle < 750; ++cycle) rig.Cycle();  // 2 s of stand-up, 1 s of hold
  const double nominal = model::CalcStandingHeight(Aliengo(), model::NominalStanceJoints());
  EXPECT_LT(start, nominal - 0.1);
  EXPECT_NEAR(rig.height(), nominal, 0.005);
}

TEST(DaemonControllerTest, FeedForwardIsTheTorqueTheStanceNeeds) {
  StandRig rig(model::NominalStanceJoints());
  for (int cycle = 0; cycle < 500; ++cycle) rig.Cycle();
  const model::Vector12& tau = rig.sim().hardware().motor_torques();
  const model::Vector12 ff(rig.controller().feed_forward().stance.data());
  // The PD adds little on top: the model's statics match the ODE robot's (up to joint friction).
  EXPECT_LT((tau - ff).cwiseAbs().maxCoeff(), 1.0)
      << "motor " << tau.transpose() << "\nff " << ff.transpose();
  EXPECT_GT(ff.cwiseAbs().maxCoeff(), 5.0);
}

TEST(DaemonControllerTest, StandsBeforeItsFirstStepEnds) {
  StandRig rig(model::NominalStanceJoints());
  rig.Cycle();
  EXPECT_EQ(rig.controller().state().mode, daemon::ControlMode::kStandingUp);
  EXPECT_FALSE(rig.controller().state().safety.damping);
}

// metrics.json says what ended a walk that fell after the safety supervisor latched: its first
// fault and when (here an e-stop, through the command queue as the DDS bridge would send it).
TEST(DaemonControllerTest, MetricsNameTheSafetyFaultThatLatchedAndWhen) {
  StandRig rig(model::NominalStanceJoints());
  for (int cycle = 0; cycle < 250; ++cycle) rig.Cycle();  // 1 s
  EXPECT_NE(rig.controller().MetricsJson().find("\"safety_fault\": null"), std::string::npos);
  daemon::ValidatedCommand estop;
  estop.kind = daemon::CommandKind::kEStop;
  rig.controller().Command(estop);
  for (int cycle = 0; cycle < 25; ++cycle) rig.Cycle();  // 0.1 s
  ASSERT_TRUE(rig.controller().state().safety.damping);
  const std::string json = rig.controller().MetricsJson();
  const std::string expected = "\"fault\": \"" +
                               std::string(daemon::ToString(daemon::Fault::kEStop)) +
                               "\", \"joint\": null}";
  EXPECT_NE(json.find(expected), std::string::npos) << json.substr(json.find("safety_fault"));
  const std::size_t at = json.find("\"safety_fault\": {\"time_s\": ");
  ASSERT_NE(at, std::string::npos);
  const double t = std::stod(json.substr(at + std::string("\"safety_fault\": {\"time_s\": ").size()));
  EXPECT_GT(t, 0.99);  // latched within the cycles after the command, not before
  EXPECT_LT(t, 1.02);
}

}  // namespace
}  // namespace surefoot::sim
