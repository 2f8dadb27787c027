// The stride TO with Ipopt (mpc/to/stride_optimizer.h) and the GRF envelope
// (mpc/to/grf_envelope.h) on the paper's full stride: crawl, 4.0 s, target 10 cm ahead.

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "model/algorithms.h"
#include "model/robot_model.h"
#include "mpc/ocp/problem.h"
#include "mpc/to/grf_envelope.h"
#include "mpc/to/stride_optimizer.h"
#include "mpc_test_util.h"

namespace surefoot::mpc {
namespace {

constexpr int kFR = 0;
constexpr int kFL = 1;

// A square safe region of half-width `half` around `centre` on level ground: four half-spaces
// A p + b >= 0 with the edge normals pointing inwards.
FootholdRegion SquareRegion(const Vector2& centre, double half) {
  FootholdRegion r;
  r.A << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0;
  r.b << -(centre.x() - half), centre.x() + half, -(centre.y() - half), centre.y() + half;
  return r;
}

// Default settings, but with room for sanitizer builds (about 100 times slower than release).
ToSettings TestSettings() {
  ToSettings s;
  s.max_cpu_time_s = 600.0;
  return s;
}

class ToStrideTest : public ::testing::Test {
 protected:
  ToStrideTest()
      : model_(testing::AliengoCentroidal()),
        problem_(MakeLocomotionProblem(model_, testing::TestMpcConfig())),
        x0_(testing::NominalStandingState()) {}

  // The paper's stride with `probing_leg` first, on level ground.
  Plan MakeStridePlan(int probing_leg) const {
    CrawlRequest request;
    request.first_leg = probing_leg;
    request.num_swings = 4;
    request.base_displacement_B = Vector3(config::GaitConfig{}.target_distance_m, 0.0, 0.0);
    return MakeCrawlPlan(model_, x0_, 0.0, config::GaitConfig{}, request);
  }

  // Solves the stride of `plan`; the trajectory is in optimizer_.
  ToStatus Solve(const Plan& plan) {
    problem_.plan = plan;
    return optimizer_.Solve(0.0, x0_);
  }

  double WeightShare() const { return -model_.mass() * model_.gravity().z() / 4.0; }

  const CentroidalModel& model_;
  OptimalControlProblem problem_;
  StateVector x0_;
  StrideOptimizer optimizer_{problem_, TestSettings()};
};

TEST_F(ToStrideTest, FlatGroundEnvelopeCarriesMoreThanAQuarterOfTheWeight) {
  const Plan plan = MakeStridePlan(kFR);
  ASSERT_TRUE(IsUsable(Solve(plan))) << optimizer_.info().message;
  const StrideResult result = CalcStrideResult(model_, plan, optimizer_.trajectory());
  const GrfEnvelope& env = result.envelope;
  EXPECT_EQ(env.leg, kFR);
  // While the other legs swing, the probing foot is one of three supports.
  EXPECT_GT(env.f_max_W().z(), 1.2 * WeightShare());
  // It pushes down at every instant of its stance, never more than the robot weighs.
  EXPECT_GT(env.f_min_W().z(), 0.0);
  EXPECT_LT(env.f_max_W().z(), 4.0 * WeightShare());
  // The analysed stance starts at the probing swing's touch-down and runs to the stride's end.
  EXPECT_DOUBLE_EQ(env.t_touchdown, plan.schedule.swing(0).t_touchdown);
  EXPECT_NEAR(env.t_end, 4.0, 1e-9);
  // The probing foot lands near its target, 10 cm ahead of where it stood.
  EXPECT_LT((env.p_WF.head<2>() - plan.touchdowns[0].p_WF.head<2>()).norm(), 0.02);
  EXPECT_NEAR(env.p_WF.x() - plan.p_WF_initial[kFR].x(), 0.10, 0.02);
}

// Explicit Euler at the TO's 0.1 s, following the swing's normal velocity reference alone, lands
// the feet 2.7 to 3.5 cm above the ground, and stance feet creep up by 3 mm over the stride; the
// position feedback of the foot velocity constraints (kFootPositionErrorGain) keeps every foot
// that the plan has in stance on the ground.
TEST_F(ToStrideTest, StanceFeetStandOnTheGround) {
  const Plan plan = MakeStridePlan(kFR);
  ASSERT_TRUE(IsUsable(Solve(plan))) << optimizer_.info().message;
  const StrideTrajectory& traj = optimizer_.trajectory();
  const StrideResult result = CalcStrideResult(model_, plan, traj);
  ASSERT_EQ(result.num_touchdowns, 4);
  for (int i = 0; i < result.num_touchdowns; ++i) {
    const OptimizedTouchdown& td = result.touchdowns[static_cast<std::size_t>(i)];
    EXPECT_NEAR(td.p_WF.z(), td.p_WF_reference.z(), 0.003) << "leg " << td.leg << " at t " << td.t;
  }
  EXPECT_LT(testing::CalcMaxStanceFootHeightError(plan, traj.times, traj.states), 0.003);
}

// The Aliengo with its trunk made left-right symmetric: Unitree's trunk CoM sits 3.8 mm to the
// left and its inertia has small y products, which shift about 1 N between the sides.
const CentroidalModel& SymmetricAliengo() {
  static const CentroidalModel model = [] {
    std::ifstream file(std::string(SUREFOOT_SOURCE_DIR) + "/config/aliengo.urdf");
    std::stringstream text;
    text << file.rdbuf();
    std::string urdf = text.str();
    const auto replace = [&urdf](const std::string& from, const std::string& to) {
      const std::size_t at = urdf.find(from);
      if (at == std::string::npos) throw std::runtime_error("aliengo.urdf has no '" + from + "'");
      urdf.replace(at, from.size(), to);
    };
    replace("xyz=\"0.008811 0.003839 0.000273\"", "xyz=\"0.008811 0 0.000273\"");
    replace("ixy=\"0.001703617\" ixz=\"0.000235941\" iyy=\"0.24693924\" iyz=\"0.000119783\"",
            "ixy=\"0\" ixz=\"0.000235941\" iyy=\"0.24693924\" iyz=\"0\"");
    const model::RobotModel robot = model::RobotModel::LoadFromString(urdf, "symmetric aliengo");
    return CentroidalModel(robot, model::NominalStanceJoints());
  }();
  return model;
}

TEST(ToMirrorTest, MirroredProbingLegsGiveMirroredEnvelopes) {
  const CentroidalModel& model = SymmetricAliengo();
  OptimalControlProblem problem = MakeLocomotionProblem(model, testing::TestMpcConfig());
  StrideOptimizer optimizer(problem, TestSettings());
  const auto envelope_of = [&](int leg) {
    model::Vector12 q = model::NominalStanceJoints();
    Vector3 p_BF;
    Matrix3 J;
    model.leg(0).Calc(q.segment<3>(0), &p_BF, &J);
    const StateVector x0 = model.MakeState(Vector3(0.0, 0.0, -p_BF.z()), Vector3::Zero(), q);
    CrawlRequest request;
    request.first_leg = leg;
    request.base_displacement_B = Vector3(0.1, 0.0, 0.0);
    problem.plan = MakeCrawlPlan(model, x0, 0.0, config::GaitConfig{}, request);
    EXPECT_TRUE(IsUsable(optimizer.Solve(0.0, x0))) << optimizer.info().message;
    return CalcGrfEnvelope(model, problem.plan, optimizer.trajectory(), leg);
  };
  const GrfEnvelope right = envelope_of(kFR);
  const GrfEnvelope left = envelope_of(kFL);
  // Mirroring about the sagittal plane flips y: the y extremes swap and change sign, the x and z
  // extremes stay.
  constexpr double kTolerance = 0.02;  // N, of forces up to 100 N
  EXPECT_NEAR(right.f_min_W().x(), left.f_min_W().x(), kTolerance);
  EXPECT_NEAR(right.f_max_W().x(), left.f_max_W().x(), kTolerance);
  EXPECT_NEAR(right.f_min_W().z(), left.f_min_W().z(), kTolerance);
  EXPECT_NEAR(right.f_max_W().z(), left.f_max_W().z(), kTolerance);
  EXPECT_NEAR(right.f_min_W().y(), -left.f_max_W().y(), kTolerance);
  EXPECT_NEAR(right.f_max_W().y(), -left.f_min_W().y(), kTolerance);
  EXPECT_NEAR(right.t_touchdown, left.t_touchdown, 1e-12);
  EXPECT_NEAR(right.p_WF.x(), left.p_WF.x(), 1e-4);
  EXPECT_NEAR(right.p_WF.y(), -left.p_WF.y(), 1e-4);
  // Not trivially mirrored: the probing foot pushes sideways.
  EXPECT_GT(right.f_max_W().y() - right.f_min_W().y(), 1.0);
}

// The exact Hessian's gradient differences with the costs' values and gradients only
// (CostTerm::AddGradient) and with their full quadratic approximations, as before: the same
// solution to the bit, iteration for iteration (bench_mpc's BM_StrideTo compares their speed).
TEST_F(ToStrideTest, GradientOnlyCostsGiveTheSameSolutionToTheBit) {
  const Plan plan = MakeStridePlan(kFR);
  problem_.plan = plan;
  ToSettings full_settings = TestSettings();
  full_settings.gradient_only_costs = false;
  StrideOptimizer full(problem_, full_settings);
  ASSERT_TRUE(IsUsable(full.Solve(0.0, x0_))) << full.info().message;
  ASSERT_TRUE(IsUsable(optimizer_.Solve(0.0, x0_))) << optimizer_.info().message;
  EXPECT_TRUE(optimizer_.transcription().gradient_only_costs());
  EXPECT_FALSE(full.transcription().gradient_only_costs());
  EXPECT_EQ(optimizer_.info().iterations, full.info().iterations);
  const StrideTrajectory& a = optimizer_.trajectory();
  const StrideTrajectory& b = full.trajectory();
  ASSERT_EQ(a.num_intervals(), b.num_intervals());
  for (int k = 0; k < a.num_intervals(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_EQ(a.states[i], b.states[i]) << "node " << k;
    EXPECT_EQ(a.inputs[i], b.inputs[i]) << "node " << k;
  }
  EXPECT_EQ(a.states.back(), b.states.back());
}

TEST_F(ToStrideTest, EveryForceIsInsideItsFrictionCone) {
  const Plan plan = MakeStridePlan(kFR);
  ASSERT_TRUE(IsUsable(Solve(plan))) << optimizer_.info().message;
  const StrideTrajectory& traj = optimizer_.trajectory();
  const double mu = testing::TestMpcConfig().friction_coefficient;
  int stance_forces = 0;
  for (int k = 0; k < traj.num_intervals(); ++k) {
    const auto ks = static_cast<std::size_t>(k);
    const ContactFlags contact = plan.schedule.ContactsAt(traj.times[ks]);
    for (int leg = 0; leg < 4; ++leg) {
      const Vector3 f = traj.inputs[ks].segment<3>(idx::Force(leg));
      if (!contact[static_cast<std::size_t>(leg)]) {
        EXPECT_LT(f.norm(), 1e-6) << "swing force, node " << k << " leg " << leg;
        continue;
      }
      ++stance_forces;
      EXPECT_LE(f.head<2>().norm(), mu * f.z() + 1e-6) << "node " << k << " leg " << leg << ": " << f.transpose();
    }
  }
  EXPECT_GT(stance_forces, 3 * traj.num_intervals());
}

TEST_F(ToStrideTest, TouchdownsStayInsideTheirSafeRegions) {
  // Each safe region is a 3 cm square 5 cm ahead of the target: the tracking cost would land
  // outside, the hard foot placement constraint keeps every foot inside.
  Plan plan = MakeStridePlan(kFR);
  for (int j = 0; j < plan.schedule.num_swings(); ++j) {
    TouchdownTarget& td = plan.touchdowns[static_cast<std::size_t>(j)];
    td.has_region = true;
    td.region = SquareRegion(td.p_WF.head<2>() + Vector2(0.05, 0.0), 0.015);
  }
  ASSERT_TRUE(IsUsable(Solve(plan))) << optimizer_.info().message;
  const StrideResult result = CalcStrideResult(model_, plan, optimizer_.trajectory());
  ASSERT_EQ(result.num_touchdowns, 4);
  for (int i = 0; i < result.num_touchdowns; ++i) {
    const OptimizedTouchdown& td = result.touchdowns[static_cast<std::size_t>(i)];
    EXPECT_TRUE(td.has_region);
    EXPECT_GE(td.region_margin, -1e-6) << "leg " << td.leg << " at " << td.p_WF.transpose();
    // Inside means moved: at least the 3.5 cm from the target to the region's near edge.
    EXPECT_GT(td.p_WF.x() - td.p_WF_reference.x(), 0.035 - 1e-6) << "leg " << td.leg;
  }
  EXPECT_EQ((result.envelope.p_WF - result.touchdowns[0].p_WF).norm(), 0.0);
}

TEST_F(ToStrideTest, UnreachableRegionFailsWithAStatus) {
  // The probing foot's region lies 1.5 m to the side: no leg reaches it while the other three
  // stand where they are. A feasible stride converges in tens of iterations; 40 bound the test.
  Plan plan = MakeStridePlan(kFR);
  TouchdownTarget& td = plan.touchdowns[0];
  td.has_region = true;
  td.region = SquareRegion(td.p_WF.head<2>() + Vector2(0.0, -1.5), 0.02);
  problem_.plan = plan;
  ToSettings settings = TestSettings();
  settings.max_iterations = 40;
  StrideOptimizer optimizer(problem_, settings);
  const ToStatus status = optimizer.Solve(0.0, x0_);
  const ToInfo& info = optimizer.info();
  EXPECT_FALSE(IsUsable(status)) << info.message;
  EXPECT_EQ(info.status, status);
  EXPECT_GT(info.constraint_violation, 0.1);
  EXPECT_NE(info.message.find(std::string(ToString(status))), std::string::npos) << info.message;
  EXPECT_NE(info.message.find("largest violation"), std::string::npos) << info.message;
  EXPECT_TRUE(optimizer.trajectory().states.empty()) << "a failed solve keeps the old trajectory";
}

TEST_F(ToStrideTest, IpoptPrintsNothing) {
  const Plan plan = MakeStridePlan(kFL);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  Solve(plan);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(out.empty()) << out.substr(0, 400);
  EXPECT_TRUE(err.empty()) << err.substr(0, 400);
}

TEST_F(ToStrideTest, ProbingSequenceHoldsEachEnvelopeForceInTurn) {
  const Plan plan = MakeStridePlan(kFR);
  ASSERT_TRUE(IsUsable(Solve(plan))) << optimizer_.info().message;
  const GrfEnvelope env = CalcGrfEnvelope(model_, plan, optimizer_.trajectory(), kFR);
  config::ProbingConfig probing;
  const ProbingSequence seq = MakeProbingSequence(env, 10.0, probing);
  EXPECT_EQ(seq.leg, kFR);
  EXPECT_DOUBLE_EQ(seq.t_begin(), 10.0);
  EXPECT_NEAR(seq.t_end(), 10.0 + 6 * probing.envelope_hold_s, 1e-12);
  for (std::size_t i = 0; i < seq.segments.size(); ++i) {
    EXPECT_NEAR(seq.segments[i].t_end - seq.segments[i].t_begin, probing.envelope_hold_s, 1e-12);
    if (i > 0) {
      EXPECT_DOUBLE_EQ(seq.segments[i].t_begin, seq.segments[i - 1].t_end);
      EXPECT_LE(seq.segments[i - 1].f_W.z(), seq.segments[i].f_W.z()) << "loads gradually";
    }
    bool from_envelope = false;
    for (const ForceSample& s : env.forces) from_envelope = from_envelope || s.f_W == seq.segments[i].f_W;
    EXPECT_TRUE(from_envelope) << "segment " << i;
  }
  EXPECT_EQ(seq.segments.back().f_W, env[EnvelopeForce::kMaxZ].f_W);
  ProbingSpec spec;
  seq.ApplyTo(&spec);
  EXPECT_EQ(spec.leg, kFR);
  EXPECT_EQ(spec.num_forces, kNumEnvelopeForces);
  EXPECT_EQ(spec.forces[5].f_W, seq.segments[5].f_W);
}

TEST(ToSettingsTest, BadSettingsAreRefusedWithTheFieldAndValue) {
  const OptimalControlProblem problem =
      MakeLocomotionProblem(testing::AliengoCentroidal(), testing::TestMpcConfig());
  ToSettings s;
  s.dt_s = 5.0;
  try {
    StrideOptimizer optimizer(problem, s);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ToSettings.dt_s = 5"), std::string::npos) << e.what();
  }
  s = ToSettings{};
  s.print_level = 13;
  EXPECT_THROW(StrideOptimizer(problem, s), std::invalid_argument);
}

TEST(ToEnvelopeTest, LegWithoutSwingIsRefused) {
  const CentroidalModel& model = testing::AliengoCentroidal();
  const StateVector x0 = testing::NominalStandingState();
  CrawlRequest request;
  request.first_leg = kFR;
  request.num_swings = 1;
  const Plan plan = MakeCrawlPlan(model, x0, 0.0, config::GaitConfig{}, request);
  StrideTrajectory traj;
  traj.times = {0.0, 2.0};
  traj.states = {x0, x0};
  traj.inputs = {InputVector::Zero()};
  try {
    CalcGrfEnvelope(model, plan, traj, kFL);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leg 1 has no swing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace surefoot::mpc
