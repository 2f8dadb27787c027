// Loading config/aliengo.urdf into a RobotModel: the figures it must carry, the merging of fixed
// links, and the refusal of bad URDFs with a message naming the file, the element and the value.

#include "model/robot_model.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include "model/algorithms.h"
#include "model/spatial.h"
#include "tests/model/model_test_util.h"

namespace surefoot::model {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::Aliengo;
using testing::AliengoUrdfPath;

std::string ReadFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

const std::string& AliengoText() {
  static const std::string text = ReadFile(AliengoUrdfPath());
  return text;
}

// The project's URDF with `from` replaced by `to` (which must occur exactly once).
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = AliengoText();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The message LoadFromString throws for `urdf` (fails the test if it does not throw).
std::string LoadError(const std::string& urdf, const std::string& source = "bad.urdf") {
  try {
    RobotModel::LoadFromString(urdf, source);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "the URDF was accepted";
  return "";
}

TEST(RobotModelTest, TotalMassIsTheSumOfTheUrdfMasses) {
  EXPECT_NEAR(Aliengo().total_mass(), 24.937, 1e-9);
  double body_sum = 0.0;
  for (const Body& body : Aliengo().bodies()) body_sum += body.inertia.mass;
  EXPECT_NEAR(body_sum, 24.937, 1e-9);
}

TEST(RobotModelTest, FixedLinksAreMergedIntoTheirMovingParents) {
  const RobotModel& model = Aliengo();
  EXPECT_EQ(model.body(0).name, "trunk");
  EXPECT_THAT(model.body(0).merged, AllOf(HasSubstr("imu_link"), HasSubstr("FR_hip_rotor"),
                                          HasSubstr("RL_hip_rotor")));
  EXPECT_EQ(model.body(BodyIndex(1, 0)).merged, "FL_thigh_rotor");
  EXPECT_EQ(model.body(BodyIndex(2, 1)).merged, "RR_calf_rotor");
  EXPECT_EQ(model.body(BodyIndex(3, 2)).merged, "RL_foot");
  // trunk 11.644 + imu 0.001 + 4 hip rotors 0.146; calf 0.207 + foot 0.06.
  EXPECT_NEAR(model.body(0).inertia.mass, 11.644 + 0.001 + 4 * 0.146, 1e-12);
  EXPECT_NEAR(model.body(BodyIndex(0, 2)).inertia.mass, 0.207 + 0.06, 1e-12);
}

// The merged bodies must carry the same mass distribution as the raw URDF links: the total spatial
// inertia about the trunk origin, summed link by link straight from urdfdom at a random pose,
// equals the base block of M (the composite inertia of the whole robot).
TEST(RobotModelTest, MergedInertiaEqualsTheRawUrdfLinksAtRandomJointAngles) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDF(AliengoText());
  ASSERT_TRUE(urdf_model);
  std::mt19937 rng(7);
  const RobotModel& model = Aliengo();
  RobotData data(model);
  for (int trial = 0; trial < 5; ++trial) {
    Configuration config;
    config.q = testing::RandomJoints(model, rng);
    Matrix6 I_total = Matrix6::Zero();
    const auto to_isometry = [](const urdf::Pose& pose) {
      Isometry3 X = Isometry3::Identity();
      X.translation() << pose.position.x, pose.position.y, pose.position.z;
      X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                      pose.rotation.z).toRotationMatrix();
      return X;
    };
    std::function<void(const urdf::LinkConstSharedPtr&, const Isometry3&)> visit =
        [&](const urdf::LinkConstSharedPtr& link, const Isometry3& X_BLink) {
          if (link->inertial) {
            const urdf::Inertial& in = *link->inertial;
            const Isometry3 X_BCm = X_BLink * to_isometry(in.origin);
            Matrix3 I_Cm;
            I_Cm << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
            SpatialInertia part;
            part.mass = in.mass;
            part.p_BCm = X_BCm.translation();
            part.I_BCm = X_BCm.linear() * I_Cm * X_BCm.linear().transpose();
            I_total += spatial::SpatialInertiaMatrix(part);
          }
          for (const auto& joint : link->child_joints) {
            Isometry3 X_LinkChild = to_isometry(joint->parent_to_joint_origin_transform);
            for (int j = 0; j < kNumJoints; ++j) {
              if (joint->name == JointName(j)) {
                const Vector3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
                X_LinkChild.rotate(Eigen::AngleAxisd(config.q[j], axis));
              }
            }
            visit(urdf_model->getLink(joint->child_link_name), X_BLink * X_LinkChild);
          }
        };
    visit(urdf_model->getRoot(), Isometry3::Identity());
    CalcMassMatrix(model, config, &data);
    EXPECT_LT((data.M.topLeftCorner<6, 6>() - I_total).norm(), 1e-12 * I_total.norm()) << trial;
  }
}

TEST(RobotModelTest, JointLimitsAreTheUrdfOnesWithTheSdkThighRange) {
  const RobotModel& model = Aliengo();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const JointLimits& hip = model.joint_limits(JointIndex(leg, 0));
    const JointLimits& thigh = model.joint_limits(JointIndex(leg, 1));
    const JointLimits& calf = model.joint_limits(JointIndex(leg, 2));
    EXPECT_DOUBLE_EQ(hip.lower, -1.2217304763960306);
    EXPECT_DOUBLE_EQ(hip.upper, 1.2217304763960306);
    EXPECT_DOUBLE_EQ(thigh.lower, -0.524);
    EXPECT_DOUBLE_EQ(thigh.upper, 3.927);
    EXPECT_DOUBLE_EQ(calf.lower, -2.775073510670984);
    EXPECT_DOUBLE_EQ(calf.upper, -0.6457718232379019);
    EXPECT_DOUBLE_EQ(hip.effort, 35.278);
    EXPECT_DOUBLE_EQ(thigh.velocity, 20.0);
    EXPECT_DOUBLE_EQ(calf.effort, 44.4);
    EXPECT_DOUBLE_EQ(calf.velocity, 15.89);
  }
}

TEST(RobotModelTest, LegGeometryAndCollisionShapesComeFromTheUrdf) {
  const RobotModel& model = Aliengo();
  EXPECT_DOUBLE_EQ(model.foot_radius(), 0.0265);
  EXPECT_TRUE(model.trunk_box_size().isApprox(Vector3(0.647, 0.150, 0.112)));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegGeometry& g = model.leg_geometry(leg);
    const double front = leg < 2 ? 1.0 : -1.0;
    const double left = leg % 2 == 1 ? 1.0 : -1.0;
    EXPECT_TRUE(g.p_BHip.isApprox(Vector3(front * 0.2407, left * 0.051, 0.0))) << leg;
    EXPECT_DOUBLE_EQ(g.hip_to_thigh_y, left * 0.0868);
    EXPECT_DOUBLE_EQ(g.thigh_length, 0.25);
    EXPECT_DOUBLE_EQ(g.calf_length, 0.25);
  }
}

// Unitree's own file hangs `trunk` below a massless root `base`: the model must be the same.
TEST(RobotModelTest, AMasslessRootAboveTheTrunkChangesNothing) {
  const std::string with_root = Edited(
      "<robot name=\"aliengo\">",
      "<robot name=\"aliengo\"><link name=\"base\"/><joint name=\"floating_base\" type=\"fixed\">"
      "<origin xyz=\"0.1 0 0.2\" rpy=\"0 0 0.3\"/><parent link=\"base\"/><child link=\"trunk\"/></joint>");
  const RobotModel model = RobotModel::LoadFromString(with_root, "with_root.urdf");
  EXPECT_EQ(model.body(0).name, "trunk");
  std::mt19937 rng(3);
  const Configuration config = testing::RandomConfiguration(model, rng);
  RobotData data(model);
  RobotData reference(Aliengo());
  CalcMassMatrix(model, config, &data);
  CalcMassMatrix(Aliengo(), config, &reference);
  EXPECT_LT((data.M - reference.M).norm(), 1e-12);
}

TEST(RobotModelTest, MissingFileIsRefusedWithThePath) {
  try {
    RobotModel::LoadFromFile("/nonexistent/dir/robot.urdf");
    FAIL() << "accepted a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("/nonexistent/dir/robot.urdf"), HasSubstr("no such file")));
  }
}

TEST(RobotModelTest, MalformedXmlIsRefusedWithTheFileNameAndUrdfdomsReason) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("surefoot_truncated_" + std::to_string(::getpid()) + ".urdf");
  {
    std::ofstream file(path);
    file << AliengoText().substr(0, AliengoText().size() / 2);
  }
  std::string message;
  try {
    RobotModel::LoadFromFile(path);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  EXPECT_THAT(message, AllOf(HasSubstr(path.string()), HasSubstr("malformed URDF"), HasSubstr("urdfdom")));
}

TEST(RobotModelTest, MissingInertialOnAMovingLinkIsRefused) {
  const std::string urdf = Edited(
      R"(<inertial>  <!-- U:490-494 -->
      <origin xyz="0.002781 6.3e-05 -0.142518" rpy="0 0 0"/>
      <mass value="0.207"/>
      <inertia ixx="0.002129279" ixy="3.9e-08" ixz="5.757e-06" iyy="0.002141463" iyz="-5.16e-07" izz="3.7583e-05"/>
    </inertial>)",
      "");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("link 'FR_calf'"),
                                     HasSubstr("FR_calf_joint"), HasSubstr("no <inertial>")));
}

TEST(RobotModelTest, UnknownJointTypeIsRefused) {
  const std::string urdf = Edited(R"(<joint name="FL_calf_joint" type="revolute">)",
                                  R"(<joint name="FL_calf_joint" type="screw">)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("FL_calf_joint"), HasSubstr("screw")));
}

TEST(RobotModelTest, PrismaticLegJointIsRefused) {
  const std::string urdf = Edited(R"(<joint name="RR_thigh_joint" type="revolute">)",
                                  R"(<joint name="RR_thigh_joint" type="prismatic">)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("leg joint 'RR_thigh_joint'"), HasSubstr("prismatic"),
                                     HasSubstr("revolute or continuous")));
}

TEST(RobotModelTest, FloatingJointOutsideTheLegsIsRefused) {
  const std::string urdf = Edited(
      "</robot>",
      R"(<link name="payload"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="payload_joint" type="floating"><parent link="trunk"/><child link="payload"/></joint>
</robot>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("joint 'payload_joint'"), HasSubstr("floating"),
                                     HasSubstr("only the 12 leg joints may move")));
}

TEST(RobotModelTest, TwoRootsAreRefusedAsNotATree) {
  const std::string urdf = Edited("</robot>", R"(<link name="stray"/></robot>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("Two root links"), HasSubstr("stray")));
}

TEST(RobotModelTest, ACycleIsRefusedAsNotATree) {
  const std::string urdf = Edited(
      "</robot>",
      R"(<joint name="loop" type="fixed"><parent link="FR_foot"/><child link="trunk"/></joint></robot>)");
#if defined(__SANITIZE_ADDRESS__)
  // urdfdom leaks the links of a cyclic graph (a shared_ptr ring) when it refuses it.
  const __lsan::ScopedDisabler urdfdom_leaks_cycles;
#endif
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("not a valid tree")));
}

TEST(RobotModelTest, CalfHangingFromTheHipIsRefusedAsWrongStructure) {
  const std::string urdf = Edited(R"(<parent link="FR_thigh"/>
    <child link="FR_calf"/>)",
                                  R"(<parent link="FR_hip"/>
    <child link="FR_calf"/>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("joint 'FR_calf_joint'"), HasSubstr("'FR_hip'"),
                                     HasSubstr("must be attached to 'FR_thigh'")));
}

TEST(RobotModelTest, MissingFootLinkIsRefused) {
  std::string urdf = Edited(R"(<link name="RL_foot">)", R"(<link name="RL_toe">)");
  urdf = urdf.replace(urdf.find(R"(<child link="RL_foot"/>)"), 23, R"(<child link="RL_toe"/>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("missing foot link 'RL_foot'")));
}

TEST(RobotModelTest, FootWithoutSphereCollisionIsRefused) {
  const std::string urdf = Edited(R"(<link name="FL_foot">
    <inertial>  <!-- 2/5 m r^2 with m = 0.06, r = 0.0265 -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="1.6854e-05" ixy="0" ixz="0" iyy="1.6854e-05" iyz="0" izz="1.6854e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.0265"/></geometry>)",
                                  R"(<link name="FL_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.01 0.01"/></geometry>)");
  EXPECT_THAT(LoadError(urdf), HasSubstr("foot link 'FL_foot' has no sphere collision"));
}

TEST(RobotModelTest, MissingLegJointIsRefused) {
  const std::string urdf = Edited(R"(<joint name="RL_calf_joint" type="revolute">)",
                                  R"(<joint name="RL_knee" type="revolute">)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("missing leg joint 'RL_calf_joint'")));
}

TEST(RobotModelTest, NanMassIsRefusedWithTheValueAndTheLink) {
  const std::string urdf = Edited(R"(<!-- U:437-441 -->
      <origin xyz="-0.005607 0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="0.639"/>)",
                                  R"(<!-- U:437-441 -->
      <origin xyz="-0.005607 0.003877 -0.048199" rpy="0 0 0"/>
      <mass value="nan"/>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("nan"), HasSubstr("FR_thigh")));
}

TEST(RobotModelTest, InfiniteJointOriginIsRefused) {
  const std::string urdf = Edited(R"(<origin xyz="-0.2407 0.051 0" rpy="0 0 0"/>)",
                                  R"(<origin xyz="-0.2407 inf 0" rpy="0 0 0"/>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("inf"), HasSubstr("RL_hip_joint")));
}

TEST(RobotModelTest, NonPositiveMassIsRefusedWithTheValue) {
  const std::string urdf = Edited(R"(<mass value="11.644"/>)", R"(<mass value="-2.5"/>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("link 'trunk'"), HasSubstr("mass -2.5 kg"), HasSubstr("> 0")));
}

TEST(RobotModelTest, NonPositiveDefiniteInertiaIsRefusedWithTheValues) {
  const std::string urdf = Edited(
      R"(<inertia ixx="0.051944892" ixy="0.001703617" ixz="0.000235941" iyy="0.24693924")",
      R"(<inertia ixx="0.051944892" ixy="0.5" ixz="0.000235941" iyy="0.24693924")");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("link 'trunk'"), HasSubstr("0.5"),
                                     HasSubstr("not positive definite")));
}

// Every <collision> of config/aliengo.urdf, on the body its link moves with, at its origin: the
// foot spheres on the calves (the foot frame), the thigh boxes half a thigh down.
TEST(RobotModelTest, CollisionShapesAreTheUrdfsCollisionsOnTheirBodies) {
  const RobotModel& model = Aliengo();
  const std::vector<CollisionShape>& shapes = model.collision_shapes();
  ASSERT_EQ(shapes.size(), 17u);
  EXPECT_EQ(shapes[0].link, "trunk");
  EXPECT_EQ(shapes[0].type, CollisionShape::Type::kBox);
  EXPECT_TRUE(shapes[0].size.isApprox(Vector3(0.647, 0.150, 0.112)));
  int feet = 0;
  for (const CollisionShape& shape : shapes) {
    if (shape.link == "RL_foot") {
      EXPECT_EQ(shape.body, BodyIndex(3, 2));
      EXPECT_EQ(shape.type, CollisionShape::Type::kSphere);
      EXPECT_DOUBLE_EQ(shape.size.x(), 0.0265);
      EXPECT_TRUE(shape.X_BodyShape.translation().isApprox(model.p_CalfFoot(3)));
    }
    if (shape.link == "FL_thigh") {
      EXPECT_EQ(shape.body, BodyIndex(1, 1));
      EXPECT_TRUE(shape.X_BodyShape.translation().isApprox(Vector3(0.0, 0.0, -0.125)));
      // rpy (0, pi/2, 0): the box's 0.25 m edge (its x) runs along the thigh (-z of the link).
      EXPECT_NEAR(std::abs((shape.X_BodyShape.linear() * Vector3::UnitX()).z()), 1.0, 1e-12);
    }
    if (shape.link == "FR_hip") {
      EXPECT_EQ(shape.type, CollisionShape::Type::kCylinder);
      EXPECT_DOUBLE_EQ(shape.size.x(), 0.046);
      EXPECT_DOUBLE_EQ(shape.size.y(), 0.0418);
    }
    feet += shape.type == CollisionShape::Type::kSphere ? 1 : 0;
  }
  EXPECT_EQ(feet, 4);
}

TEST(RobotModelTest, MeshCollisionIsRefused) {
  const std::string urdf = Edited(R"(<geometry><box size="0.25 0.0208 0.016"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the knee motor: fixed to the thigh (inboard); merged into RR_thigh. -->)",
                                  R"(<geometry><mesh filename="calf.stl"/></geometry>
    </collision>
  </link>
  <!-- Rotor of the knee motor: fixed to the thigh (inboard); merged into RR_thigh. -->)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("bad.urdf"), HasSubstr("link 'RR_calf'"),
                                     HasSubstr("is a mesh")));
}

TEST(RobotModelTest, NonPositiveCollisionSizeIsRefusedWithTheValue) {
  const std::string urdf = Edited(R"(<geometry><box size="0.647 0.15 0.112"/></geometry>)",
                                  R"(<geometry><box size="0.647 0 0.112"/></geometry>)");
  EXPECT_THAT(LoadError(urdf), AllOf(HasSubstr("link 'trunk': collision 0"),
                                     HasSubstr("size (0.647 0 0.112) m"), HasSubstr("> 0")));
}

// ---- bounds: inputs that exhausted the stack (a segfault) are refused with a message ----

// The Aliengo with a chain of `links` extra links fixed one to the next, hanging off the trunk.
std::string WithFixedChain(int links) {
  std::string chain;
  std::string parent = "trunk";
  for (int i = 0; i < links; ++i) {
    const std::string name = "chain_" + std::to_string(i);
    chain += "<link name=\"" + name + "\"/><joint name=\"" + name + "_joint\" type=\"fixed\">"
             "<parent link=\"" + parent + "\"/><child link=\"" + name + "\"/></joint>\n";
    parent = name;
  }
  return Edited("</robot>", chain + "</robot>");
}

TEST(RobotModelBoundsTest, RefusesALongFixedChainOfLinks) {
  EXPECT_THAT(LoadError(WithFixedChain(20000)),
              ::testing::MatchesRegex("bad.urdf: 200[0-9][0-9] <link> elements: at most 256"));
}

TEST(RobotModelBoundsTest, RefusesATreeDeeperThanItsBoundWithinTheLinkCount) {
  EXPECT_THAT(LoadError(WithFixedChain(200)),
              ::testing::HasSubstr("joints from the root: at most 64"));
}

TEST(RobotModelBoundsTest, RefusesXmlNestedTooDeep) {
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  for (int i = 0; i < 100000; ++i) deep += "</a>";
  EXPECT_THAT(LoadError(Edited("</robot>", deep + "</robot>")),
              ::testing::HasSubstr("bad.urdf: XML elements nested more than 32 deep"));
}

TEST(RobotModelBoundsTest, CommentsAndQuotedAngleBracketsDoNotCountAsNesting) {
  std::string comments;
  for (int i = 0; i < 100; ++i) comments += "<!-- <a> <b> -->";
  const std::string text = Edited("</robot>", comments + "<!-- x --></robot>");
  EXPECT_NO_THROW(RobotModel::LoadFromString(text, "comments.urdf"));
}

TEST(RobotModelBoundsTest, RefusesAnInertiaBreakingTheTriangleInequality) {
  const std::string urdf = Edited(
      R"(<inertia ixx="0.051944892" ixy="0.001703617" ixz="0.000235941" iyy="0.24693924" iyz="0.000119783" izz="0.270948307"/>)",
      R"(<inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.2"/>)");
  EXPECT_THAT(LoadError(urdf),
              ::testing::HasSubstr("link 'trunk': inertia (ixx iyy izz ixy ixz iyz) = (0.05 0.05 0.2 0 0 0) "
                                   "breaks the triangle inequality of a rigid body"));
}

}  // namespace
}  // namespace surefoot::model
