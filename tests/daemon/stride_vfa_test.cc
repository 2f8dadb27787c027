// The VFA where SEND's stride request meets the elevation map: the planner thread's
// StridePlannerComponent (daemon/locomotion.h) adapts the stride plan's touch-downs on the
// latest map (FootholdAdapter::AdaptPlan, daemon/foothold_adapter.h) before the stride TO
// (Ipopt) solves it. A reference foothold inside a gap comes out in its safe region, the TO
// touches down there and not in the gap, and the response carries the region back; the same
// request blind, or map-aided without a map, is planned on the whole plane.

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "daemon/locomotion.h"
#include "model/algorithms.h"
#include "tests/terrain/synthetic_maps.h"
#include "tests/testing/aliengo.h"
#include "tests/testing/shipped_config.h"

namespace surefoot::daemon {
namespace {

using surefoot::testing::Aliengo;
const config::ControllerConfig& Shipped() { return surefoot::testing::ShippedControllerConfig(); }

constexpr int kFl = 1;
constexpr double kGapBegin = 0.30;  // m in x: a missing plank's hole across the whole map's width
constexpr double kGapEnd = 0.40;

bool InGap(const mpc::Vector3& p) { return p.x() > kGapBegin && p.x() < kGapEnd; }

// The ground at z = 0, the gap's floor 12 cm below; fresh at the map's time (10 s).
void PublishGapMap(MapSource* maps) {
  const auto made = terrain::testing::MakeMap(
      [](double x, double) { return x > kGapBegin && x < kGapEnd ? -0.12 : 0.0; });
  maps->BeginWrite() = *made;
  maps->Publish();
}

// SEND's first request of a walk from the nominal stance at the origin, at the map's time: the
// stride's base target and every reference foothold one target distance ahead, FL first. FL's
// reference (x ~ 0.34) and FR's lie in the gap; the hind feet's (x ~ -0.14) do not.
probing::StrideRequest FirstRequest(const mpc::CentroidalModel& model, bool use_map) {
  const model::Vector12 q = model::NominalStanceJoints();
  const mpc::StateVector x0 = model.MakeState(
      mpc::Vector3(0.0, 0.0, model::CalcStandingHeight(Aliengo(), q)), mpc::Vector3::Zero(), q);
  mpc::NodeKinematics kin;
  model.CalcKinematics(x0, mpc::InputVector::Zero(), false, &kin);
  const double d = Shipped().gait.target_distance_m;
  probing::StrideRequest r;
  r.id = 1;
  r.t0 = std::chrono::duration<double>(terrain::testing::MapTime()).count();
  r.x0 = x0;
  r.leg = kFl;
  r.target_pose << x0.segment<3>(mpc::idx::kBasePosition), 0.0, 0.0, 0.0;
  r.target_pose[0] += d;
  for (std::size_t l = 0; l < 4; ++l) r.p_ref_WF[l] = kin.p_WF[l] + mpc::Vector3(d, 0.0, 0.0);
  r.use_map = use_map;
  return r;
}

// One planner job on `request`; its response.
class PlannerRig {
 public:
  explicit PlannerRig(bool with_map)
      : model_(Aliengo(), model::NominalStanceJoints()),
        maps_(std::make_unique<MapSource>()),
        component_(planning_, model_, Shipped(), maps_.get(),
                   [this](std::string_view line) { lines_.emplace_back(line); }) {
    if (with_map) PublishGapMap(maps_.get());
  }

  const probing::StrideResponse& Solve(const probing::StrideRequest& request) {
    planning_.requests.back() = request;
    planning_.requests.Publish();
    EXPECT_TRUE(component_.RunPending());
    component_.Publish();
    planning_.responses.Fetch();
    return planning_.responses.latest();
  }

  const mpc::CentroidalModel& model() const { return model_; }
  const FootholdAdapter& adapter() const { return component_.foothold_adapter(); }
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  mpc::CentroidalModel model_;
  StridePlanning planning_;
  std::unique_ptr<MapSource> maps_;
  std::vector<std::string> lines_;
  StridePlannerComponent component_;
};

double Margin(const mpc::TouchdownTarget& target, const mpc::Vector3& p) {
  return (target.region.A * p + target.region.b).minCoeff();
}

TEST(StrideVfa, AReferenceFootholdInAGapIsPlannedInItsSafeRegion) {
  PlannerRig rig(/*with_map=*/true);
  const probing::StrideRequest request = FirstRequest(rig.model(), /*use_map=*/true);
  ASSERT_TRUE(InGap(request.p_ref_WF[kFl])) << request.p_ref_WF[kFl].transpose();
  const probing::StrideResponse& response = rig.Solve(request);
  ASSERT_TRUE(response.usable()) << static_cast<int>(response.status);
  EXPECT_EQ(response.id, request.id);

  // What the TO was given for FL: the VFA's foothold, out of the gap, inside its safe region,
  // whose half-spaces exclude the reference in the gap.
  const mpc::TouchdownTarget& fl = response.targets[kFl];
  ASSERT_TRUE(fl.has_region);
  EXPECT_FALSE(InGap(fl.p_WF)) << fl.p_WF.transpose();
  EXPECT_GT(Margin(fl, fl.p_WF), 0.0);
  EXPECT_LT(Margin(fl, request.p_ref_WF[kFl]), 0.0);
  EXPECT_NEAR(fl.normal_W.z(), 1.0, 1e-3);  // level ground around it
  EXPECT_EQ(fl.p_WF, rig.adapter().stride_adaptation(0).p_W);  // FL is the stride's first swing

  // The TO touched down there: the probing foothold (the envelope's) is out of the gap and in
  // the region, to within the relaxed barrier's 5 mm.
  const mpc::GrfEnvelope& envelope = response.result.envelope;
  std::printf("FL reference (%.3f %.3f %.3f) in the gap -> VFA (%.3f %.3f %.3f), TO touch-down "
              "(%.3f %.3f %.3f), its margin in the region %.1f mm\n",
              request.p_ref_WF[kFl].x(), request.p_ref_WF[kFl].y(), request.p_ref_WF[kFl].z(),
              fl.p_WF.x(), fl.p_WF.y(), fl.p_WF.z(), envelope.p_WF.x(), envelope.p_WF.y(),
              envelope.p_WF.z(), 1e3 * Margin(fl, envelope.p_WF));
  EXPECT_EQ(envelope.leg, kFl);
  EXPECT_FALSE(InGap(envelope.p_WF)) << envelope.p_WF.transpose();
  EXPECT_GT(Margin(fl, envelope.p_WF), -0.005) << envelope.p_WF.transpose();
  EXPECT_LT((envelope.p_WF - fl.p_WF).head<2>().norm(), 0.03);

  // The hind feet's references were safe already: they stand, each with a region around it.
  for (const int hind : {2, 3}) {
    const mpc::TouchdownTarget& t = response.targets[static_cast<std::size_t>(hind)];
    EXPECT_TRUE(t.has_region) << hind;
    EXPECT_LT((t.p_WF - request.p_ref_WF[static_cast<std::size_t>(hind)]).head<2>().norm(), 0.011)
        << hind;
  }
  ASSERT_EQ(rig.lines().size(), 1u);
  EXPECT_EQ(rig.lines()[0], "footholds adapted on elevation map #1");
}

TEST(StrideVfa, BlindOrWithoutAMapTheReferenceStandsOnTheWholePlane) {
  // Blind, with the map there: the plan is the reference's, so the TO steps into the gap.
  PlannerRig mapped(/*with_map=*/true);
  const probing::StrideRequest blind = FirstRequest(mapped.model(), /*use_map=*/false);
  const probing::StrideResponse& b = mapped.Solve(blind);
  ASSERT_TRUE(b.usable());
  for (std::size_t l = 0; l < 4; ++l) {
    EXPECT_FALSE(b.targets[l].has_region) << l;
    EXPECT_EQ(b.targets[l].p_WF, blind.p_ref_WF[l]) << l;
  }
  EXPECT_TRUE(InGap(b.result.envelope.p_WF)) << b.result.envelope.p_WF.transpose();
  ASSERT_EQ(mapped.lines().size(), 1u);
  EXPECT_EQ(mapped.lines()[0], "blind walk: footholds not adapted, no safe regions");

  // Map-aided but no map has come: the whole plane, said once for two requests.
  PlannerRig no_map(/*with_map=*/false);
  probing::StrideRequest request = FirstRequest(no_map.model(), /*use_map=*/true);
  for (int k = 0; k < 2; ++k) {
    request.id = static_cast<std::uint64_t>(k + 1);
    const probing::StrideResponse& r = no_map.Solve(request);
    ASSERT_TRUE(r.usable());
    EXPECT_FALSE(r.targets[kFl].has_region);
    EXPECT_EQ(r.targets[kFl].p_WF, request.p_ref_WF[kFl]);
  }
  ASSERT_EQ(no_map.lines().size(), 1u);
  EXPECT_EQ(no_map.lines()[0], "no elevation map: the safe regions are the whole plane");
  EXPECT_EQ(no_map.adapter().counts()[static_cast<std::size_t>(terrain::AdaptStatus::kNoMap)],
            8u);  // two strides of four touch-downs
}

}  // namespace
}  // namespace surefoot::daemon
