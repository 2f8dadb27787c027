#pragma once
// A robot with its trunk welded to the world over one row of tilting planks, without gravity, its
// joints held by a PD of the test's own (SimHardware stays off): for placing a leg against a plank
// exactly and moving only that leg. Row 0 starts at x = 1; plank 0 (right, y < 0) spans x 1 ..
// 1.25, y -0.2025 .. -0.0025, z 0.102 .. 0.12 (sim/terrain_spec.h defaults).

#include <ode/ode.h>

#include "model/algorithms.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "tests/sim/sim_test_util.h"

namespace surefoot::sim::testing {

inline constexpr double kRowStartX = 1.0;
inline constexpr double kPlankFarY = -0.2025;   // far end of plank 0
inline constexpr double kPlankUnderside = 0.102;
inline constexpr double kPlankTop = 0.12;

inline PlankFieldSpec OneRowOfPlanks() {
  PlankFieldSpec s;
  s.start_x = {kRowStartX, kRowStartX};
  s.rows = 1;
  s.spring_stiffness = {1000.0, 1000.0};
  s.spring_preload = {45.0, 45.0};
  s.deck.length_before = 0.0;
  s.deck.length_after = 0.0;
  return s;
}

inline SimConfig WeightlessConfig(bool self_collision = true) {
  SimConfig config = DefaultSimConfig();
  config.world.gravity_mps2 = 0.0;
  config.world.self_collision = self_collision;
  return config;
}

class WeldedRig {
 public:
  explicit WeldedRig(const SimConfig& config = WeightlessConfig())
      : sim_(Aliengo(), config, TerrainSpec{.field = OneRowOfPlanks()}, StartPose{},
             model::NominalStanceJoints(), 1) {
    hook_ = sim_.world().AddPreStepHook([this](double) {
      const RobotTruth& truth = sim_.robot().truth();
      const model::Vector12 tau = kp_ * (q_ref_ - truth.q) - kd_ * truth.qd;
      sim_.robot().AddJointTorques(tau);
    });
  }
  WeldedRig(const WeldedRig&) = delete;
  WeldedRig& operator=(const WeldedRig&) = delete;
  ~WeldedRig() {
    sim_.world().RemoveHook(hook_);
    if (weld_ != nullptr) dJointDestroy(weld_);
  }

  // Places the trunk at X_WB (welded there) and the joints at q, held at q.
  void Place(const model::Isometry3& X_WB, const model::Vector12& q) {
    if (weld_ != nullptr) dJointDestroy(weld_);
    sim_.robot().Place(X_WB, q);
    weld_ = dJointCreateFixed(sim_.world().ode_world(), nullptr);
    dJointAttach(weld_, sim_.robot().body(0), nullptr);
    dJointSetFixed(weld_);
    q_ref_ = q;
  }
  void Hold(int joint, double angle) { q_ref_[joint] = angle; }
  void Step(int steps) {
    for (int i = 0; i < steps; ++i) sim_.Step();
  }

  Simulation& sim() { return sim_; }
  const RobotTruth& truth() const { return sim_.robot().truth(); }

 private:
  Simulation sim_;
  dJointID weld_ = nullptr;
  int hook_ = 0;
  model::Vector12 q_ref_ = model::Vector12::Zero();
  double kp_ = 40.0;  // N m / rad
  double kd_ = 1.0;   // N m s / rad
};

// Knee (the calf body's origin) and foot centre of `leg` at `truth`, in W.
inline std::pair<model::Vector3, model::Vector3> KneeAndFoot(const RobotTruth& truth, int leg) {
  model::RobotData data(Aliengo());
  model::CalcForwardKinematics(Aliengo(), model::Configuration{truth.X_WB, truth.q}, &data);
  return {data.X_WBody[static_cast<std::size_t>(model::BodyIndex(leg, 2))].translation(),
          data.p_WF[static_cast<std::size_t>(leg)]};
}

// The point of the calf's centre line (knee to foot) at height z, in W.
inline model::Vector3 CalfPointAtHeight(const RobotTruth& truth, int leg, double z) {
  const auto [knee, foot] = KneeAndFoot(truth, leg);
  const double s = (knee.z() - z) / (knee.z() - foot.z());
  return knee + s * (foot - knee);
}

// Base pose and joints that put `q_leg` on `leg` with its foot at (y_foot, z_foot) and its hip
// at x_hip, the trunk level and the other legs folded high; for placing a leg by its foot.
inline std::pair<model::Isometry3, model::Vector12> PoseWithFootAt(int leg, const model::Vector3& q_leg,
                                                                   double x_hip, double y_foot,
                                                                   double z_foot) {
  model::Vector12 q;
  for (int l = 0; l < model::kNumLegs; ++l) q.segment<3>(3 * l) = model::Vector3(0.0, 1.2, -2.6);
  q.segment<3>(3 * leg) = q_leg;
  model::RobotData data(Aliengo());
  model::CalcForwardKinematics(Aliengo(), model::Configuration{model::Isometry3::Identity(), q}, &data);
  const model::Vector3 p_BF = data.p_WF[static_cast<std::size_t>(leg)];
  const model::Vector3 p_BHip = Aliengo().p_BHip(leg);
  model::Isometry3 X_WB = model::Isometry3::Identity();
  X_WB.translation() = model::Vector3(x_hip - p_BHip.x(), y_foot - p_BF.y(), z_foot - p_BF.z());
  return {X_WB, q};
}

}  // namespace surefoot::sim::testing
