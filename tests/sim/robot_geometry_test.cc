// The robot's collision geometry comes from the URDF's <collision> elements (issue 12): every link
// collides with the terrain, adjacent links never with each other, other legs do; a calf catches
// a plank's edge (it passed through before, when only feet and trunk collided); a leg beneath a
// plank that bears on it is trapped in the ground truth; a robot that collapses rests on its
// trunk and legs, the parts' forces summing to its weight.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/algorithms.h"
#include "sim/robot_sim.h"
#include "sim/run_judge.h"
#include "tests/sim/sim_test_util.h"
#include "tests/sim/welded_rig.h"

namespace surefoot::sim {
namespace {

using testing::Aliengo;
constexpr int kFR = 0;
constexpr int kFL = 1;

model::Isometry3 ToIsometry(const dReal* p, const dReal* R) {
  model::Isometry3 X = model::Isometry3::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = R[4 * i + j];
    X.translation()[i] = p[i];
  }
  return X;
}

TEST(RobotGeometryTest, EveryUrdfCollisionIsAGeomWhereTheModelPutsIt) {
  World world(WorldConfig{}, 1);
  RobotSim robot(Aliengo(), &world);
  const std::vector<model::CollisionShape>& shapes = Aliengo().collision_shapes();
  const std::vector<dGeomID> geoms = robot.geoms();
  // config/aliengo.urdf: the trunk box, and per leg a hip cylinder, thigh and calf boxes and a
  // foot sphere.
  ASSERT_EQ(shapes.size(), 17u);
  ASSERT_EQ(geoms.size(), shapes.size());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  model::RobotData data(Aliengo());
  for (int trial = 0; trial < 10; ++trial) {
    model::Configuration config;
    config.X_WB.linear() = Eigen::Quaterniond(1.0, 0.3 * u(rng), 0.3 * u(rng), u(rng))
                               .normalized()
                               .toRotationMatrix();
    config.X_WB.translation() = model::Vector3(u(rng), u(rng), 1.0);
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      config.q.segment<3>(3 * leg) =
          model::Vector3(0.5 * u(rng), 0.8 + 0.8 * u(rng), -1.6 + 0.8 * u(rng));
    }
    robot.Place(config.X_WB, config.q);
    model::CalcForwardKinematics(Aliengo(), config, &data);
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      const model::Isometry3 X_WShape =
          data.X_WBody[static_cast<std::size_t>(shapes[i].body)] * shapes[i].X_BodyShape;
      const model::Isometry3 X_WGeom =
          ToIsometry(dGeomGetPosition(geoms[i]), dGeomGetRotation(geoms[i]));
      EXPECT_LT((X_WGeom.translation() - X_WShape.translation()).norm(), 1e-9) << shapes[i].link;
      EXPECT_LT((X_WGeom.linear() - X_WShape.linear()).norm(), 1e-9) << shapes[i].link;
    }
  }
  int boxes = 0, spheres = 0, cylinders = 0;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    switch (dGeomGetClass(geoms[i])) {
      case dBoxClass: {
        dVector3 lengths;
        dGeomBoxGetLengths(geoms[i], lengths);
        EXPECT_DOUBLE_EQ(lengths[0], shapes[i].size.x()) << shapes[i].link;
        EXPECT_DOUBLE_EQ(lengths[2], shapes[i].size.z()) << shapes[i].link;
        ++boxes;
        break;
      }
      case dSphereClass:
        EXPECT_DOUBLE_EQ(dGeomSphereGetRadius(geoms[i]), shapes[i].size.x()) << shapes[i].link;
        ++spheres;
        break;
      case dCylinderClass: {
        dReal radius = 0.0, length = 0.0;
        dGeomCylinderGetParams(geoms[i], &radius, &length);
        EXPECT_DOUBLE_EQ(radius, 0.046) << shapes[i].link;
        EXPECT_DOUBLE_EQ(length, 0.0418) << shapes[i].link;
        ++cylinders;
        break;
      }
      default:
        ADD_FAILURE() << shapes[i].link << ": class " << dGeomGetClass(geoms[i]);
    }
  }
  EXPECT_EQ(boxes, 9);
  EXPECT_EQ(spheres, 4);
  EXPECT_EQ(cylinders, 4);
  EXPECT_EQ(robot.part_geoms(2, LegPart::kThigh).size(), 1u);
  EXPECT_EQ(robot.part_geoms(2, LegPart::kFoot).front(), robot.foot_geom(2));
}

// The two front legs swing in under the trunk (hips adducted) until they meet: with
// self-collision their feet stop against each other; without, they pass. Adjacent links, which
// overlap at every joint, never touch.
TEST(RobotGeometryTest, LegsOfDifferentLegsCollideAndAdjacentLinksNever) {
  for (const bool self_collision : {true, false}) {
    WorldConfig config;
    config.gravity_mps2 = 0.0;
    config.self_collision = self_collision;
    World world(config, 1);
    RobotSim robot(Aliengo(), &world);
    model::Vector12 q = model::NominalStanceJoints();
    robot.Place(model::Isometry3::Identity(), q);
    dJointID weld = dJointCreateFixed(world.ode_world(), nullptr);
    dJointAttach(weld, robot.body(0), nullptr);
    dJointSetFixed(weld);
    q[3 * kFR] = 0.6;   // inwards (towards +y)
    q[3 * kFL] = -0.6;  // inwards (towards -y)
    const int hook = world.AddPreStepHook([&](double) {
      robot.AddJointTorques(20.0 * (q - robot.truth().q) - 0.5 * robot.truth().qd);
    });
    int most_self_contacts = 0;
    for (int i = 0; i < 1000; ++i) {
      world.Step();
      if (i == 0) {
        EXPECT_EQ(world.num_contacts(), 0) << "adjacent links touched";
      }
      most_self_contacts = std::max(most_self_contacts, robot.truth().self_contacts);
    }
    const double fr_y = robot.truth().p_WF[kFR].y();
    const double fl_y = robot.truth().p_WF[kFL].y();
    world.RemoveHook(hook);
    dJointDestroy(weld);
    if (self_collision) {
      EXPECT_GT(most_self_contacts, 0);
      EXPECT_LT(robot.truth().q[3 * kFR], 0.45);
      EXPECT_LT(fr_y, fl_y) << "the feet crossed";
    } else {
      EXPECT_EQ(most_self_contacts, 0);
      EXPECT_GT(robot.truth().q[3 * kFR], 0.55);
      EXPECT_GT(fr_y, fl_y) << "the feet did not cross";
    }
  }
}

// The FR leg hangs beside plank 0's far end, slanted out, its foot low enough to pass beneath the
// plank and far enough out not to reach under it; its hip then swings it in. Its calf strikes the
// plank's end face and stops there; with the leg's hip, thigh and calf geoms off (the geometry of
// before issue 12: feet and trunk only) it passes more than 5 cm into the plank.
TEST(RobotGeometryTest, CalfCatchesAPlanksEdgeWhereItPassedThroughBefore) {
  constexpr double kMidPlank = 0.5 * (testing::kPlankUnderside + testing::kPlankTop);
  constexpr double kCalfHalfWidth = 0.0104;  // aliengo.urdf: calf box 0.0208 across
  const model::Vector3 q_leg(-0.3, 0.6, -1.2);  // hip 0.3 rad outwards
  for (const bool leg_geoms : {true, false}) {
    testing::WeldedRig rig;
    // Hip at the row's middle, foot 7.5 cm up (it sinks 4 cm as the hip swings in: it clears
    // the ground beneath the plank); then the trunk moved sideways so that the calf's inner face
    // is 7 mm outside the plank's far end at mid-plank height.
    auto [X_WB, q] = testing::PoseWithFootAt(kFR, q_leg, testing::kRowStartX + 0.125, -0.3, 0.075);
    rig.Place(X_WB, q);
    const double calf_y = testing::CalfPointAtHeight(rig.truth(), kFR, kMidPlank).y();
    X_WB.translation().y() += testing::kPlankFarY - kCalfHalfWidth - 0.007 - calf_y;
    rig.Place(X_WB, q);
    ASSERT_LT(rig.truth().p_WF[kFR].y() + 0.0265, testing::kPlankFarY) << "foot under the plank";
    if (!leg_geoms) {
      for (const LegPart part : {LegPart::kHip, LegPart::kThigh, LegPart::kCalf}) {
        for (dGeomID g : rig.sim().robot().part_geoms(kFR, part)) dGeomDisable(g);
      }
    }
    rig.Hold(3 * kFR, -0.05);  // swing in by 0.25 rad
    int calf_contacts = 0;
    double calf_force = 0.0;
    bool trapped = false;
    for (int i = 0; i < 1500; ++i) {
      rig.Step(1);
      const auto calf = static_cast<std::size_t>(LegPart::kCalf);
      calf_contacts += rig.truth().part_contacts[kFR][calf];
      calf_force = std::max(calf_force, rig.truth().f_WPart[kFR][calf].norm());
      trapped |= rig.truth().plank_on_leg[kFR].plank >= 0;
    }
    const double inner_face =
        testing::CalfPointAtHeight(rig.truth(), kFR, kMidPlank).y() + kCalfHalfWidth;
    if (leg_geoms) {
      EXPECT_GT(calf_contacts, 0);
      EXPECT_GT(calf_force, 5.0);
      EXPECT_LT(inner_face, testing::kPlankFarY + 0.003) << "the calf entered the plank";
      EXPECT_LT(rig.truth().q[3 * kFR], -0.2);  // held out by the plank
      EXPECT_FALSE(trapped) << "nothing of the leg is beneath the plank";
    } else {
      EXPECT_EQ(calf_contacts, 0);
      EXPECT_GT(inner_face, testing::kPlankFarY + 0.05) << "the calf did not pass through";
      EXPECT_GT(rig.truth().q[3 * kFR], -0.1);
      EXPECT_EQ(rig.truth().part_contacts[kFR][static_cast<std::size_t>(LegPart::kFoot)], 0);
    }
    // The plank held level either way (a calf against its end face does not tilt it).
    EXPECT_LT(std::abs(rig.sim().terrain().truth().planks[0].tilt), 0.01);
  }
}

// The FR leg reaches in beneath plank 0 from beyond its far end, its foot and lower calf below the
// underside: beneath the plank but not touching it, it is not trapped. Then its hip lifts it into
// the underside; the plank, at its stop, bears on it: the ground truth says trapped, and the
// run's judge records the trapping.
TEST(RobotGeometryTest, LegBeneathAPlankThatBearsOnItIsTrapped) {
  testing::WeldedRig rig;
  const model::Vector3 q_leg(0.8, 0.6, -1.2);  // hip 0.8 rad inwards: the leg reaches in low
  const auto [X_WB, q] =
      testing::PoseWithFootAt(kFR, q_leg, testing::kRowStartX + 0.125, -0.16, 0.045);
  rig.Place(X_WB, q);
  RunJudge judge(EvaluationConfig{}, 245.0);
  double t = 0.0;
  int touching = 0;
  for (int cycle = 0; cycle < 50; ++cycle) {  // 0.2 s held
    rig.Step(4);
    t += 0.004;
    judge.Observe(t, 0.004, rig.truth(), 0.4);
    for (const int n : rig.truth().part_contacts[kFR]) touching += n;
  }
  ASSERT_EQ(touching, 0) << "the leg touches the plank before it is lifted";
  EXPECT_LT(rig.truth().p_WF[kFR].y(), -0.15);  // the foot is beneath the plank's far part
  EXPECT_GT(rig.truth().p_WF[kFR].y(), testing::kPlankFarY);
  EXPECT_EQ(rig.truth().plank_on_leg[kFR].plank, -1);
  EXPECT_TRUE(judge.trap_episodes().empty());
  rig.Hold(3 * kFR, 1.0);  // lift: the foot and calf rise into the underside
  for (int cycle = 0; cycle < 150; ++cycle) {  // 0.6 s
    rig.Step(4);
    t += 0.004;
    judge.Observe(t, 0.004, rig.truth(), 0.4);
  }
  const PlankOnLeg& on = rig.truth().plank_on_leg[kFR];
  EXPECT_EQ(on.plank, 0);
  EXPECT_TRUE(on.part == LegPart::kFoot || on.part == LegPart::kCalf) << ToString(on.part);
  EXPECT_GT(on.force_n, 5.0);
  EXPECT_LT(rig.truth().q[3 * kFR], 0.95) << "the plank did not hold the leg down";
  for (int leg = 1; leg < model::kNumLegs; ++leg) EXPECT_EQ(rig.truth().plank_on_leg[leg].plank, -1);
  ASSERT_EQ(judge.trap_episodes().size(), 1u);
  EXPECT_EQ(judge.trap_episodes()[0].leg, kFR);
  EXPECT_EQ(judge.trap_episodes()[0].plank, 0);
  EXPECT_GT(judge.trap_episodes()[0].start_s, 0.2);
  EXPECT_EQ(judge.legs_trapped(), 1);
  EXPECT_LT(std::abs(rig.sim().terrain().truth().planks[0].tilt), 0.01);
}

// With its motors off the robot collapses onto flat ground: it comes to rest on its trunk and the
// links of its legs, and the terrain forces on every part sum to m g.
TEST(RobotGeometryTest, CollapsedRobotRestsOnTrunkAndLegsCarriedByItsWeight) {
  testing::FlatGroundRig rig;
  rig.Run(3.0);
  double fz = 0.0;
  int leg_link_contacts = 0;
  const RobotTruth& truth = rig.robot.truth();
  double max_speed = 0.0;
  for (int i = 0; i < 500; ++i) {
    rig.world.Step();
    fz += truth.f_WTrunk.z();
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      for (int part = 0; part < kNumLegParts; ++part) {
        fz += truth.f_WPart[static_cast<std::size_t>(leg)][static_cast<std::size_t>(part)].z();
      }
    }
    max_speed = std::max(max_speed, truth.v_WB.norm());
  }
  fz /= 500.0;
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    for (const LegPart part : {LegPart::kHip, LegPart::kThigh, LegPart::kCalf}) {
      leg_link_contacts +=
          truth.part_contacts[static_cast<std::size_t>(leg)][static_cast<std::size_t>(part)];
    }
  }
  const double weight = rig.robot.total_mass() * 9.81;
  EXPECT_LT(max_speed, 0.01);
  EXPECT_GT(truth.trunk_contacts, 0);
  EXPECT_GT(leg_link_contacts, 0);
  EXPECT_NEAR(fz, weight, 0.02 * weight);
}

}  // namespace
}  // namespace surefoot::sim
