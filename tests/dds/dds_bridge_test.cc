// The DDS bridge over loopback with a stand-in robot (fake_robot.h): every command answered,
// only accepted ones handed on, the e-stop's own path, telemetry, events, probe reports, maps,
// and the stop when the walking operator's liveliness is lost.

#include "daemon/dds_bridge.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>
#include <stdexcept>
#include <thread>

#include "tests/dds/dds_test_env.h"
#include "tests/dds/fake_robot.h"
#include "tests/dds/test_operator.h"

namespace surefoot::daemon {
namespace {

using dds::testing::TestOperator;
using std::chrono::milliseconds;
using std::chrono::seconds;

template <typename Predicate>
bool Eventually(Predicate done, std::chrono::nanoseconds timeout = seconds(5)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return true;
}

class BridgeTest : public ::testing::Test {
 protected:
  BridgeTest() : daemon_domain_(1), operator_domain_(2) {
    config_.robot = dds::testing::UniqueRobotName("bridge");
    config_.domain = daemon_domain_.id();
    config_.telemetry_rate_hz = 100.0;
    config_.log = false;
  }

  void StartBridge() {
    bridge_ = std::make_unique<DdsBridge>(config_, robot_.Hooks());
    bridge_->Start();
  }

  std::unique_ptr<TestOperator> Connect(milliseconds lease = milliseconds(500)) {
    auto op = std::make_unique<TestOperator>(operator_domain_.id(), config_.robot, lease);
    EXPECT_TRUE(op->Connect());
    return op;
  }

  // Stands the robot up through the bridge.
  void Stand(TestOperator& op) {
    const auto reply = op.Send(surefoot_CMD_STAND);
    ASSERT_TRUE(reply.has_value());
    ASSERT_TRUE(reply->accepted) << reply->text;
    ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }));
  }

  dds::testing::LoopbackDomain daemon_domain_;
  dds::testing::LoopbackDomain operator_domain_;
  BridgeConfig config_;
  testing::FakeRobot robot_;
  std::unique_ptr<DdsBridge> bridge_;
};

TEST_F(BridgeTest, AcceptedCommandIsAnsweredAndHandedOn) {
  StartBridge();
  auto op = Connect();
  const surefoot_Command stand = op->Make(surefoot_CMD_STAND);
  const auto reply = op->Send(stand);
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(reply->accepted);
  EXPECT_EQ(reply->reason, surefoot_REASON_NONE);
  EXPECT_STREQ(reply->text, "accepted: stand");
  // Answered once it took effect: the robot is standing up by then (or, on a slow machine,
  // already stood up: the stand-in takes 40 ms), and has the command.
  EXPECT_TRUE(reply->mode == surefoot_MODE_STANDING_UP || reply->mode == surefoot_MODE_STANDING)
      << dds::ModeName(reply->mode);
  ASSERT_FALSE(robot_.received().empty());
  const ValidatedCommand handed = robot_.received().front();
  EXPECT_EQ(handed.kind, CommandKind::kStand);
  EXPECT_EQ(handed.session, stand.session);
  EXPECT_EQ(handed.sequence_number, stand.sequence_number);
  EXPECT_EQ(handed.id, 1u);
  EXPECT_FALSE(handed.internal);
  EXPECT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }));
}

TEST_F(BridgeTest, IllegalTransitionIsRefusedWithoutEffect) {
  StartBridge();
  auto op = Connect();
  const auto reply = op->Send(surefoot_CMD_WALK);
  ASSERT_TRUE(reply.has_value());
  EXPECT_FALSE(reply->accepted);
  EXPECT_EQ(reply->reason, surefoot_REASON_ILLEGAL_TRANSITION);
  EXPECT_STREQ(reply->text, "walk is not allowed in mode DAMPED: allowed in STANDING, WALKING");
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_TRUE(robot_.received().empty());
  EXPECT_EQ(robot_.mode(), OperatorMode::kDamped);
  EXPECT_EQ(bridge_->stats().commands_refused, 1u);
}

TEST_F(BridgeTest, NaNSpeedIsRefusedWithoutEffect) {
  StartBridge();
  auto op = Connect();
  Stand(*op);
  surefoot_Command walk = op->Make(surefoot_CMD_WALK);
  walk.walk.speed = std::numeric_limits<double>::quiet_NaN();
  const auto reply = op->Send(walk);
  ASSERT_TRUE(reply.has_value());
  EXPECT_FALSE(reply->accepted);
  EXPECT_EQ(reply->reason, surefoot_REASON_NOT_FINITE);
  EXPECT_STREQ(reply->text, "walk.speed = nan is not a finite number");
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_EQ(robot_.received().size(), 1u);  // only the stand
  EXPECT_EQ(robot_.mode(), OperatorMode::kStanding);
}

TEST_F(BridgeTest, ReplayedCommandIsRefused) {
  StartBridge();
  auto op = Connect();
  const surefoot_Command stand = op->Make(surefoot_CMD_STAND);
  ASSERT_TRUE(op->Send(stand).value_or(surefoot_Reply{}).accepted);
  const auto again = op->Send(stand);
  ASSERT_TRUE(again.has_value());
  EXPECT_FALSE(again->accepted);
  EXPECT_EQ(again->reason, surefoot_REASON_REPLAYED);
  std::this_thread::sleep_for(milliseconds(50));
  EXPECT_EQ(robot_.received().size(), 1u);
}

TEST_F(BridgeTest, StaleCommandIsRefused) {
  StartBridge();
  auto op = Connect();
  surefoot_Command stand = op->Make(surefoot_CMD_STAND);
  stand.stamp_ns -= 3'000'000'000;
  const auto reply = op->Send(stand);
  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->reason, surefoot_REASON_STALE);
  EXPECT_EQ(robot_.mode(), OperatorMode::kDamped);
}

TEST_F(BridgeTest, EStopReachesTheRtPathBeforeTheReply) {
  StartBridge();
  auto op = Connect();
  const auto reply = op->Send(surefoot_CMD_ESTOP);
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(reply->accepted);
  EXPECT_EQ(robot_.estops(), 1);
}

TEST_F(BridgeTest, FaultLatchedRefusesStandUntilReset) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->Send(surefoot_CMD_ESTOP).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kFault; }));
  EXPECT_EQ(op->Send(surefoot_CMD_STAND).value_or(surefoot_Reply{}).reason,
            surefoot_REASON_FAULT_LATCHED);
  ASSERT_TRUE(op->Send(surefoot_CMD_RESET).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kDamped; }));
  EXPECT_TRUE(op->Send(surefoot_CMD_STAND).value_or(surefoot_Reply{}).accepted);
}

TEST_F(BridgeTest, WalkIsHandedOnNormalised) {
  StartBridge();
  auto op = Connect();
  Stand(*op);
  surefoot_Command walk = op->Make(surefoot_CMD_WALK);
  walk.walk.probe = false;
  walk.walk.use_map = false;
  walk.walk.direction_B[0] = 0.0;
  walk.walk.direction_B[1] = -0.5;
  const auto reply = op->Send(walk);
  ASSERT_TRUE(reply.has_value());
  ASSERT_TRUE(reply->accepted) << reply->text;
  EXPECT_STREQ(reply->text,
               "accepted: walk: no probing (MPC only), blind, direction (0, -1) in B at 0.025 m/s, "
               "yaw rate 0 rad/s");
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kWalking; }));
  const ValidatedCommand handed = robot_.last_received();
  EXPECT_EQ(handed.kind, CommandKind::kWalk);
  EXPECT_FALSE(handed.walk.probe);
  EXPECT_FALSE(handed.walk.use_map);
  EXPECT_DOUBLE_EQ(handed.walk.direction_B[1], -1.0);
}

TEST_F(BridgeTest, TelemetryCarriesTheSnapshotAndTheLastCommand) {
  robot_.Edit([](RobotSnapshot* s) {
    s->p_WB = {1.5, -0.5, 0.38};
    s->contact = {true, false, true, true};
    s->f_W[2] = {1.0, 2.0, 95.0};
    s->wbc.deadline_misses = 4;
  });
  StartBridge();
  auto op = Connect();
  const surefoot_Command stand = op->Make(surefoot_CMD_STAND);
  ASSERT_TRUE(op->Send(stand).value_or(surefoot_Reply{}).accepted);
  const auto telemetry = op->WaitForTelemetry([&](const surefoot_Telemetry& t) {
    return t.mode == surefoot_MODE_STANDING && t.last_sequence == stand.sequence_number;
  });
  ASSERT_TRUE(telemetry.has_value());
  EXPECT_EQ(telemetry->last_session, stand.session);
  EXPECT_EQ(telemetry->base.p_WB[0], 1.5);
  EXPECT_EQ(telemetry->base.p_WB[2], 0.38);
  EXPECT_FALSE(telemetry->contact[1]);
  EXPECT_TRUE(telemetry->contact[2]);
  EXPECT_EQ(telemetry->f_W[2][2], 95.0);
  EXPECT_EQ(telemetry->wbc.deadline_misses, 4u);
  EXPECT_GT(telemetry->cycle, 0u);
}

TEST_F(BridgeTest, TelemetryKeepsItsRate) {
  config_.telemetry_rate_hz = 20.0;
  StartBridge();
  const std::uint64_t before = bridge_->stats().telemetry_published;
  std::this_thread::sleep_for(seconds(1));
  const std::uint64_t published = bridge_->stats().telemetry_published - before;
  EXPECT_GE(published, 10u);  // a loaded machine may starve the thread, but not by half
  EXPECT_LE(published, 21u);  // never a burst
}

TEST_F(BridgeTest, FaultRaisedAndClearedAreEvents) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->Send(surefoot_CMD_ESTOP).value_or(surefoot_Reply{}).accepted);
  const auto raised = op->WaitForEvent(surefoot_EVENT_FAULT_RAISED);
  ASSERT_TRUE(raised.has_value());
  EXPECT_STREQ(raised->text, "fault raised; latched: e-stop");
  EXPECT_EQ(raised->faults, 1u);
  ASSERT_TRUE(op->Send(surefoot_CMD_RESET).value_or(surefoot_Reply{}).accepted);
  const auto cleared = op->WaitForEvent(surefoot_EVENT_FAULT_CLEARED);
  ASSERT_TRUE(cleared.has_value());
  EXPECT_STREQ(cleared->text, "faults cleared");
}

TEST_F(BridgeTest, ModeChangeIsAnEvent) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->Send(surefoot_CMD_STAND).value_or(surefoot_Reply{}).accepted);
  const auto event = op->WaitForEvent(surefoot_EVENT_MODE_CHANGED);
  ASSERT_TRUE(event.has_value());
  EXPECT_STREQ(event->text, "mode DAMPED -> STANDING_UP");
}

TEST_F(BridgeTest, ReturnSafeIsAnEvent) {
  StartBridge();
  auto op = Connect();
  Stand(*op);
  // Return-safe sends a probing walk's leg back: refused while standing, taken while walking.
  EXPECT_FALSE(op->Send(surefoot_CMD_RETURN_SAFE).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(op->Send(surefoot_CMD_WALK).value_or(surefoot_Reply{}).accepted);  // probe: true
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kWalking; }));
  ASSERT_TRUE(op->Send(surefoot_CMD_RETURN_SAFE).value_or(surefoot_Reply{}).accepted);
  const auto event = op->WaitForEvent(surefoot_EVENT_RETURN_SAFE);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->mode, surefoot_MODE_RETURNING_SAFE);
}

TEST_F(BridgeTest, ProbeReportIsPublishedAndACollapseIsAnEvent) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->probe_reports.WaitForWriters(1, seconds(5)));
  ProbeReportData report;
  report.stride = 3;
  report.leg = 1;
  report.p_WF = {0.6, 0.15, 0.0};
  report.num_envelope = 2;
  report.grf_envelope_W[0] = {0.0, 0.0, 80.0};
  report.grf_envelope_W[1] = {4.0, 0.0, 140.0};
  report.result = ProbeOutcome::kCollapsed;
  report.displacement = 0.045;
  report.num_alternatives = 1;
  report.alternatives_W[0] = {0.675, 0.15, 0.0};
  report.num_applied = 1;
  report.applied_W[0] = {0.5, 0.0, 78.0};
  ASSERT_TRUE(robot_.Report(report));
  ASSERT_TRUE(robot_.ReportEvent(surefoot_EVENT_COLLAPSE_DETECTED, 1,
                                 "leg FL: the foothold collapsed while probing; the foot lifts"));
  std::optional<surefoot_ProbeReport> got;
  std::vector<surefoot_Vector3> envelope;
  std::vector<surefoot_Vector3> applied;
  ASSERT_TRUE(Eventually([&] {
    op->probe_reports.TakeEach([&](const surefoot_ProbeReport& r, const dds_sample_info_t&) {
      got = r;
      envelope.assign(r.grf_envelope_W._buffer, r.grf_envelope_W._buffer + r.grf_envelope_W._length);
      applied.assign(r.applied_W._buffer, r.applied_W._buffer + r.applied_W._length);
    });
    return got.has_value();
  }));
  EXPECT_EQ(got->stride, 3u);
  EXPECT_EQ(got->leg, 1);
  EXPECT_EQ(got->result, surefoot_PROBE_COLLAPSED);
  ASSERT_EQ(envelope.size(), 2u);
  EXPECT_EQ(envelope[1].z, 140.0);
  ASSERT_EQ(applied.size(), 1u);
  EXPECT_EQ(applied[0].z, 78.0);
  const auto event = op->WaitForEvent(surefoot_EVENT_COLLAPSE_DETECTED);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(event->leg, 1);
  EXPECT_STREQ(event->text, "leg FL: the foothold collapsed while probing; the foot lifts");
}

TEST_F(BridgeTest, EveryProbeReportIsPublishedInOrder) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->probe_reports.WaitForWriters(1, seconds(5)));
  for (int i = 0; i < 20; ++i) {  // faster than the bridge's 50 Hz tick: none may be lost
    ProbeReportData report;
    report.stride = static_cast<std::uint64_t>(i);
    ASSERT_TRUE(robot_.Report(report));
  }
  std::vector<std::uint64_t> strides;
  ASSERT_TRUE(Eventually([&] {
    op->probe_reports.TakeEach([&](const surefoot_ProbeReport& r, const dds_sample_info_t&) {
      strides.push_back(r.stride);
    });
    return strides.size() >= 20;
  })) << strides.size() << " taken, " << bridge_->stats().probe_reports_published << " published";
  for (std::size_t i = 0; i < strides.size(); ++i) EXPECT_EQ(strides[i], i);
  EXPECT_EQ(bridge_->stats().probe_reports_published, 20u);
}

surefoot_ElevationMap MapOf(std::vector<float>& heights, std::uint32_t rows, std::uint32_t cols) {
  surefoot_ElevationMap map{};
  map.sequence_number = 8;
  map.resolution = 0.04;
  map.origin_W[0] = -1.0;
  map.origin_W[1] = -2.0;
  map.rows = rows;
  map.cols = cols;
  map.heights = {static_cast<std::uint32_t>(heights.size()), static_cast<std::uint32_t>(heights.size()),
                 heights.data(), false};
  return map;
}

TEST_F(BridgeTest, ElevationMapIsCheckedAndHandedOn) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->maps.WaitForReaders(1, seconds(5)));
  std::vector<float> heights(50 * 40, 0.1f);
  heights[3] = std::numeric_limits<float>::quiet_NaN();  // unknown cells are fine
  ASSERT_EQ(op->maps.Write(MapOf(heights, 50, 40)), DDS_RETCODE_OK);
  ElevationMapInput map;
  ASSERT_TRUE(Eventually([&] {
    map = robot_.TakeMap();
    return map.count == 1;
  }));
  EXPECT_EQ(map.rows, 50);
  EXPECT_EQ(map.cols, 40);
  EXPECT_EQ(map.sequence_number, 8u);
  EXPECT_EQ(map.resolution, 0.04);
  EXPECT_EQ(map.origin_W[1], -2.0);
  EXPECT_TRUE(std::isnan(map.heights[3]));
  EXPECT_EQ(map.heights[1999], 0.1f);
}

TEST_F(BridgeTest, ElevationMapWithWrongSizeIsRefused) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->maps.WaitForReaders(1, seconds(5)));
  std::vector<float> heights(100, 0.0f);
  ASSERT_EQ(op->maps.Write(MapOf(heights, 20, 20)), DDS_RETCODE_OK);
  ASSERT_TRUE(Eventually([&] { return bridge_->stats().maps_refused == 1; }));
  EXPECT_EQ(robot_.TakeMap().count, 0u);
}

TEST_F(BridgeTest, ElevationMapWithInfiniteHeightIsRefused) {
  StartBridge();
  auto op = Connect();
  ASSERT_TRUE(op->maps.WaitForReaders(1, seconds(5)));
  std::vector<float> heights(16, 0.0f);
  heights[5] = std::numeric_limits<float>::infinity();
  ASSERT_EQ(op->maps.Write(MapOf(heights, 4, 4)), DDS_RETCODE_OK);
  ASSERT_TRUE(Eventually([&] { return bridge_->stats().maps_refused == 1; }));
  EXPECT_EQ(robot_.TakeMap().count, 0u);
}

TEST_F(BridgeTest, WalkingOperatorFrozenForItsLeaseIsStopped) {
  StartBridge();
  auto op = Connect(milliseconds(200));
  Stand(*op);
  ASSERT_TRUE(op->Send(surefoot_CMD_WALK).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kWalking; }));
  // The operator asserts nothing more: after its 200 ms lease the bridge stops the robot.
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }, seconds(3)));
  EXPECT_EQ(robot_.stops(), 1);  // the direct stop (request_stop), not through the queue
  EXPECT_EQ(robot_.last_received().kind, CommandKind::kWalk);
  EXPECT_EQ(bridge_->stats().operator_losses, 1u);
  const auto event = op->WaitForEvent(surefoot_EVENT_OPERATOR_LOST);
  ASSERT_TRUE(event.has_value());
  EXPECT_NE(std::string(event->text).find("test@localhost"), std::string::npos) << event->text;
}

TEST_F(BridgeTest, WalkingOperatorThatLeavesIsStopped) {
  StartBridge();
  auto op = Connect(milliseconds(500));
  Stand(*op);
  ASSERT_TRUE(op->Send(surefoot_CMD_WALK).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kWalking; }));
  op.reset();  // the client's participant goes
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }, seconds(3)));
  EXPECT_EQ(robot_.stops(), 1);
}

TEST_F(BridgeTest, WalkingOperatorThatKeepsAssertingWalksOn) {
  StartBridge();
  auto op = Connect(milliseconds(200));
  Stand(*op);
  ASSERT_TRUE(op->Send(surefoot_CMD_WALK).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kWalking; }));
  for (int i = 0; i < 16; ++i) {  // 0.8 s, four leases
    op->participant.AssertLiveliness();
    std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_EQ(robot_.mode(), OperatorMode::kWalking);
  EXPECT_EQ(bridge_->stats().operator_losses, 0u);
}

TEST_F(BridgeTest, LosingAnOperatorWhoseWalkWasSupersededDoesNothing) {
  StartBridge();
  auto walker = Connect(milliseconds(200));
  auto other = Connect(milliseconds(500));
  Stand(*walker);
  ASSERT_TRUE(walker->Send(surefoot_CMD_WALK).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(other->Send(surefoot_CMD_STOP).value_or(surefoot_Reply{}).accepted);
  ASSERT_TRUE(Eventually([&] { return robot_.mode() == OperatorMode::kStanding; }));
  std::this_thread::sleep_for(milliseconds(600));  // the walker's lease lapses meanwhile
  EXPECT_EQ(bridge_->stats().operator_losses, 0u);
  EXPECT_FALSE(robot_.last_received().internal);
  EXPECT_EQ(robot_.stops(), 0);  // the other operator's stop went through the queue
}

// ---- the command path's safety ----

TEST_F(BridgeTest, ABurstOfCommandsIsCarriedOutInOrderNoneMerged) {
  StartBridge();
  auto op = Connect();
  std::vector<surefoot_Command> burst;
  for (const surefoot_CommandKind kind :
       {surefoot_CMD_STAND, surefoot_CMD_DAMP, surefoot_CMD_STAND, surefoot_CMD_DAMP,
        surefoot_CMD_STAND}) {
    burst.push_back(op->Make(kind));
  }
  for (const surefoot_Command& command : burst) ASSERT_EQ(op->commands.Write(command), DDS_RETCODE_OK);
  std::vector<surefoot_Reply> replies;
  ASSERT_TRUE(Eventually([&] {
    op->replies.TakeEach([&](const surefoot_Reply& r, const dds_sample_info_t&) {
      replies.push_back(r);
    });
    return replies.size() == burst.size();
  }));
  const std::vector<ValidatedCommand> received = robot_.received();
  ASSERT_EQ(received.size(), burst.size());
  for (std::size_t i = 0; i < burst.size(); ++i) {
    EXPECT_TRUE(replies[i].accepted) << i << ": " << replies[i].text;
    EXPECT_EQ(replies[i].sequence_number, burst[i].sequence_number);
    EXPECT_EQ(received[i].sequence_number, burst[i].sequence_number);
    EXPECT_EQ(received[i].id, i + 1);
  }
}

TEST_F(BridgeTest, AWalkInTheSameBatchAsAnEStopIsRefused) {
  StartBridge();
  auto op = Connect();
  Stand(*op);
  const surefoot_Command estop = op->Make(surefoot_CMD_ESTOP);
  const surefoot_Command walk = op->Make(surefoot_CMD_WALK);
  ASSERT_EQ(op->commands.Write(estop), DDS_RETCODE_OK);
  ASSERT_EQ(op->commands.Write(walk), DDS_RETCODE_OK);
  std::optional<surefoot_Reply> walked;
  ASSERT_TRUE(Eventually([&] {
    op->replies.TakeEach([&](const surefoot_Reply& r, const dds_sample_info_t&) {
      if (r.sequence_number == walk.sequence_number) walked = r;
    });
    return walked.has_value();
  }));
  EXPECT_FALSE(walked->accepted) << walked->text;
  EXPECT_EQ(robot_.last_received().kind, CommandKind::kStand);
  EXPECT_EQ(robot_.mode(), OperatorMode::kFault);
}

// An e-stop is acted on whatever its stamp, session or sequence number: damping is always safe.
TEST_F(BridgeTest, AnEStopIsActedOnWithoutAnyCheck) {
  StartBridge();
  auto op = Connect();
  surefoot_Command estop = op->Make(surefoot_CMD_ESTOP);
  estop.stamp_ns -= 30'000'000'000;  // 30 s old
  estop.sequence_number = 0;
  const auto reply = op->Send(estop);
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(reply->accepted) << reply->text;
  EXPECT_EQ(robot_.estops(), 1);
  EXPECT_EQ(bridge_->stats().estops_received, 1u);
}

TEST_F(BridgeTest, TheWalkingOperatorsStopTakesTheDirectPath) {
  StartBridge();
  auto op = Connect();
  Stand(*op);
  ASSERT_TRUE(op->Send(surefoot_CMD_WALK).value_or(surefoot_Reply{}).accepted);
  const auto reply = op->Send(surefoot_CMD_STOP);
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(reply->accepted) << reply->text;
  EXPECT_NE(std::string(reply->text).find("taken in rt cycle"), std::string::npos) << reply->text;
  EXPECT_EQ(robot_.stops(), 1);
  EXPECT_EQ(robot_.last_received().kind, CommandKind::kWalk);
}

// A writer that floods is limited; another operator's command still goes through.
// What reaches the intake depends on the load (the command topic keeps the last 16 samples at
// the writer and the reader, so a slow receive thread loses part of a burst before the bridge
// sees it); what the bucket lets through does not: at most its burst plus its rate times the
// time the flood took, whatever share of the flood arrived.
TEST_F(BridgeTest, AFloodingWriterIsRateLimitedAndDoesNotStarveAnotherOperator) {
  constexpr int kFlood = 200;
  config_.intake.writer_rate_hz = 10.0;
  config_.intake.writer_burst = 5;
  StartBridge();
  auto flooder = Connect();
  auto other = Connect();
  const auto started = std::chrono::steady_clock::now();
  for (int i = 0; i < kFlood; ++i) {
    surefoot_Command reset = flooder->Make(surefoot_CMD_RESET);  // refused: not in FAULT
    ASSERT_EQ(flooder->commands.Write(reset), DDS_RETCODE_OK);
  }
  std::optional<surefoot_Reply> limited;
  ASSERT_TRUE(Eventually([&] {
    flooder->replies.TakeEach([&](const surefoot_Reply& r, const dds_sample_info_t&) {
      if (r.reason == surefoot_REASON_RATE_LIMITED) limited = r;
    });
    return limited.has_value();
  }));
  // Whatever is still in flight arrives (or is lost to the history) within this wait.
  std::uint64_t received = 0;
  Eventually([&] {
    const std::uint64_t now = bridge_->stats().commands_received;
    const bool settled = now == received;
    received = now;
    if (!settled) std::this_thread::sleep_for(milliseconds(100));
    return settled || now == static_cast<std::uint64_t>(kFlood);
  });
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const BridgeStats stats = bridge_->stats();
  const std::uint64_t admitted = stats.commands_received - stats.rate_limited;
  EXPECT_GE(stats.rate_limited, 1u);
  EXPECT_LE(static_cast<double>(admitted),
            config_.intake.writer_burst + config_.intake.writer_rate_hz * elapsed_s + 1.0)
      << stats.commands_received << " received, " << stats.rate_limited << " rate-limited in "
      << elapsed_s << " s";
  EXPECT_NE(std::string(limited->text).find("faster than its limit of 10 per second"),
            std::string::npos)
      << limited->text;
  const auto reply = other->Send(surefoot_CMD_STAND);
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(reply->accepted) << reply->text;
}

TEST(BridgeConfigTest, RefusesAnIntakeRateOutOfRange) {
  BridgeConfig config;
  config.intake.writer_rate_hz = 0.0;
  try {
    ValidateBridgeConfig(config);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "dds.intake.writer_rate_hz = 0 Hz is out of range: (0, 10000] Hz");
  }
}

TEST(BridgeConfigTest, RefusesTelemetryRateAboveMaximum) {
  BridgeConfig config;
  config.telemetry_rate_hz = 5000.0;
  try {
    ValidateBridgeConfig(config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "dds.telemetry_rate_hz = 5000 Hz is out of range: (0, 1000] Hz");
  }
}

TEST(BridgeConfigTest, RefusesRobotNameWithWildcard) {
  BridgeConfig config;
  config.robot = "aliengo*";
  try {
    ValidateBridgeConfig(config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(),
                 "robot name 'aliengo*': character '*' is not allowed (letters, digits, '_' and "
                 "'-'; 1 to 63 characters)");
  }
}

TEST(BridgeConfigTest, RefusesMissingHooks) {
  BridgeConfig config;
  config.log = false;
  EXPECT_THROW(DdsBridge(config, BridgeHooks{}), std::invalid_argument);
}

TEST(BridgeNamesTest, IdlNamesMatchTheValidatorsNames) {
  for (int m = 0; m < kNumOperatorModes; ++m) {
    EXPECT_EQ(dds::ModeName(static_cast<surefoot_Mode>(m)), ToString(static_cast<OperatorMode>(m)));
  }
  for (int k = 0; k < kNumCommandKinds; ++k) {
    EXPECT_EQ(dds::CommandKindName(static_cast<surefoot_CommandKind>(k)),
              ToString(static_cast<CommandKind>(k)));
  }
  for (int r = 0; r <= static_cast<int>(RefusalReason::kSuperseded); ++r) {
    EXPECT_EQ(dds::ReasonName(static_cast<surefoot_RefusalReason>(r)),
              ToString(static_cast<RefusalReason>(r)));
  }
}

}  // namespace
}  // namespace surefoot::daemon
