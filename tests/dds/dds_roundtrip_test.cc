// Every Surefoot type written by one participant and read by another over loopback UDP (two
// domains of this process on one external domain), field by field.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "idl/dds_topics.h"
#include "tests/dds/dds_test_env.h"

namespace surefoot::dds {
namespace {

using std::chrono::seconds;

class RoundTripTest : public ::testing::Test {
 protected:
  RoundTripTest()
      : robot_(testing::UniqueRobotName("roundtrip")),
        sender_domain_(1),
        receiver_domain_(2),
        sender_(sender_domain_.id()),
        receiver_(receiver_domain_.id()) {}

  // Writes `sample` from the sender and returns what the receiver took (nullopt: nothing in 5 s).
  // `copy` turns the loaned sample into a comparable value.
  template <typename T, typename Copy>
  auto SendAndReceive(const T& sample, const Qos& qos, Copy copy)
      -> std::optional<decltype(copy(sample))> {
    const Topic<T> sender_topic(sender_);
    const Topic<T> receiver_topic(receiver_);
    const Reader<T> reader(receiver_, receiver_topic, qos);
    const Writer<T> writer(sender_, sender_topic, qos);
    // Both ends must know each other: a best-effort sample sent before the reader has matched
    // the writer is lost.
    if (!writer.WaitForReaders(1, seconds(5)) || !reader.WaitForWriters(1, seconds(5))) {
      return std::nullopt;
    }
    EXPECT_EQ(writer.Write(sample), DDS_RETCODE_OK);
    std::optional<decltype(copy(sample))> received;
    const WaitSet waitset(receiver_);
    const ReadCondition data(reader);
    waitset.Attach(data, 1);
    std::array<dds_attach_t, 2> triggered{};
    for (int attempt = 0; attempt < 50 && !received; ++attempt) {
      waitset.Wait(std::chrono::milliseconds(100), triggered);
      reader.TakeEach([&](const T& value, const dds_sample_info_t&) { received = copy(value); });
    }
    waitset.Detach(data);
    return received;
  }

  std::string robot_;
  testing::LoopbackDomain sender_domain_;
  testing::LoopbackDomain receiver_domain_;
  Participant sender_;
  Participant receiver_;
};

template <typename T>
T Same(const T& value) {
  return value;
}

TEST_F(RoundTripTest, Command) {
  surefoot_Command command{};
  command.session = 0x0123456789abcdefULL;
  command.sequence_number = 42;
  command.stamp_ns = 1'700'000'000'123'456'789;
  command.kind = surefoot_CMD_WALK;
  command.walk.probe = true;
  command.walk.use_map = false;
  command.walk.goal = surefoot_GOAL_TARGET;
  command.walk.direction_B[0] = 0.6;
  command.walk.direction_B[1] = -0.8;
  command.walk.target_W[0] = 3.25;
  command.walk.target_W[1] = -1.5;
  command.walk.speed = 0.025;
  command.walk.yaw_rate = -0.1;
  CopyText("ops@robot-pc", command.origin);
  const auto got = SendAndReceive(command, CommandWriterQos(robot_, seconds(1)), Same<surefoot_Command>);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->session, command.session);
  EXPECT_EQ(got->sequence_number, 42u);
  EXPECT_EQ(got->stamp_ns, command.stamp_ns);
  EXPECT_EQ(got->kind, surefoot_CMD_WALK);
  EXPECT_TRUE(got->walk.probe);
  EXPECT_FALSE(got->walk.use_map);
  EXPECT_EQ(got->walk.goal, surefoot_GOAL_TARGET);
  EXPECT_EQ(got->walk.direction_B[0], 0.6);
  EXPECT_EQ(got->walk.direction_B[1], -0.8);
  EXPECT_EQ(got->walk.target_W[0], 3.25);
  EXPECT_EQ(got->walk.target_W[1], -1.5);
  EXPECT_EQ(got->walk.speed, 0.025);
  EXPECT_EQ(got->walk.yaw_rate, -0.1);
  EXPECT_STREQ(got->origin, "ops@robot-pc");
}

TEST_F(RoundTripTest, Reply) {
  surefoot_Reply reply{};
  reply.session = 99;
  reply.sequence_number = 7;
  reply.kind = surefoot_CMD_STAND;
  reply.accepted = false;
  reply.reason = surefoot_REASON_ILLEGAL_TRANSITION;
  CopyText("stand is not allowed in mode WALKING", reply.text);
  reply.mode = surefoot_MODE_WALKING;
  reply.stamp_ns = 123;
  const auto got = SendAndReceive(reply, ReplyQos(robot_), Same<surefoot_Reply>);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->session, 99u);
  EXPECT_EQ(got->sequence_number, 7u);
  EXPECT_EQ(got->kind, surefoot_CMD_STAND);
  EXPECT_FALSE(got->accepted);
  EXPECT_EQ(got->reason, surefoot_REASON_ILLEGAL_TRANSITION);
  EXPECT_STREQ(got->text, "stand is not allowed in mode WALKING");
  EXPECT_EQ(got->mode, surefoot_MODE_WALKING);
  EXPECT_EQ(got->stamp_ns, 123);
}

TEST_F(RoundTripTest, Telemetry) {
  surefoot_Telemetry telemetry{};
  telemetry.stamp_ns = 11;
  telemetry.time_ns = 22;
  telemetry.cycle = 33;
  telemetry.mode = surefoot_MODE_RETURNING_SAFE;
  telemetry.walk.speed = 0.05;
  for (int i = 0; i < 3; ++i) {
    telemetry.base.p_WB[i] = 1.0 + i;
    telemetry.base.v_WB[i] = 0.1 * i;
    telemetry.base.w_B[i] = -0.2 * i;
    telemetry.external_force_W[i] = 5.0 * i;
    telemetry.external_torque_W[i] = -0.5 * i;
  }
  telemetry.base.quat_WB[0] = 1.0;
  telemetry.base.quat_WB[3] = std::numeric_limits<double>::quiet_NaN();  // not reported
  for (int j = 0; j < surefoot_NUM_JOINTS; ++j) {
    telemetry.joints.q[j] = 0.01 * j;
    telemetry.joints.qd[j] = -0.02 * j;
    telemetry.joints.tau[j] = 0.5 * j;
  }
  for (int leg = 0; leg < surefoot_NUM_LEGS; ++leg) {
    for (int k = 0; k < 3; ++k) telemetry.f_W[leg][k] = 10.0 * leg + k;
    telemetry.contact[leg] = leg % 2 == 0;
  }
  telemetry.wbc.period_ns = 4'000'000;
  telemetry.wbc.deadline_misses = 3;
  telemetry.mpc.cycle_time_p99_ns = 8'000'000;
  telemetry.faults = 0x5;
  CopyText("e-stop, hal write error", telemetry.fault_text);
  telemetry.last_session = 77;
  telemetry.last_sequence = 88;
  const auto got = SendAndReceive(telemetry, TelemetryQos(robot_), Same<surefoot_Telemetry>);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->stamp_ns, 11);
  EXPECT_EQ(got->time_ns, 22);
  EXPECT_EQ(got->cycle, 33u);
  EXPECT_EQ(got->mode, surefoot_MODE_RETURNING_SAFE);
  EXPECT_EQ(got->walk.speed, 0.05);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(got->base.p_WB[i], 1.0 + i);
    EXPECT_EQ(got->base.v_WB[i], 0.1 * i);
    EXPECT_EQ(got->base.w_B[i], -0.2 * i);
    EXPECT_EQ(got->external_force_W[i], 5.0 * i);
    EXPECT_EQ(got->external_torque_W[i], -0.5 * i);
  }
  EXPECT_EQ(got->base.quat_WB[0], 1.0);
  EXPECT_TRUE(std::isnan(got->base.quat_WB[3]));
  for (int j = 0; j < surefoot_NUM_JOINTS; ++j) {
    EXPECT_EQ(got->joints.q[j], 0.01 * j);
    EXPECT_EQ(got->joints.qd[j], -0.02 * j);
    EXPECT_EQ(got->joints.tau[j], 0.5 * j);
  }
  for (int leg = 0; leg < surefoot_NUM_LEGS; ++leg) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(got->f_W[leg][k], 10.0 * leg + k);
    EXPECT_EQ(got->contact[leg], leg % 2 == 0);
  }
  EXPECT_EQ(got->wbc.period_ns, 4'000'000);
  EXPECT_EQ(got->wbc.deadline_misses, 3u);
  EXPECT_EQ(got->mpc.cycle_time_p99_ns, 8'000'000);
  EXPECT_EQ(got->faults, 0x5u);
  EXPECT_STREQ(got->fault_text, "e-stop, hal write error");
  EXPECT_EQ(got->last_session, 77u);
  EXPECT_EQ(got->last_sequence, 88u);
}

struct ProbeReportCopy {
  surefoot_ProbeReport head;  // sequences emptied
  std::vector<surefoot_Vector3> envelope;
  std::vector<surefoot_Vector3> alternatives;
};

ProbeReportCopy CopyProbeReport(const surefoot_ProbeReport& report) {
  ProbeReportCopy copy{report, {}, {}};
  copy.envelope.assign(report.grf_envelope_W._buffer,
                       report.grf_envelope_W._buffer + report.grf_envelope_W._length);
  copy.alternatives.assign(report.alternatives_W._buffer,
                           report.alternatives_W._buffer + report.alternatives_W._length);
  copy.head.grf_envelope_W = {};
  copy.head.alternatives_W = {};
  return copy;
}

TEST_F(RoundTripTest, ProbeReport) {
  std::vector<surefoot_Vector3> envelope = {{0, 0, 80}, {5, -2, 120}, {-5, 2, 150}};
  std::vector<surefoot_Vector3> alternatives = {{0.4, 0.1, 0.0}, {0.475, 0.1, 0.0}};
  surefoot_ProbeReport report{};
  report.stamp_ns = 5;
  report.stride = 12;
  report.leg = 2;
  report.p_WF = {0.55, 0.1, -0.02};
  report.grf_envelope_W = {static_cast<std::uint32_t>(envelope.size()),
                           static_cast<std::uint32_t>(envelope.size()), envelope.data(), false};
  report.result = surefoot_PROBE_COLLAPSED;
  report.displacement = 0.045;
  report.alternatives_W = {static_cast<std::uint32_t>(alternatives.size()),
                           static_cast<std::uint32_t>(alternatives.size()), alternatives.data(),
                           false};
  const auto got = SendAndReceive(report, ProbeReportQos(robot_), CopyProbeReport);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->head.stamp_ns, 5);
  EXPECT_EQ(got->head.stride, 12u);
  EXPECT_EQ(got->head.leg, 2);
  EXPECT_EQ(got->head.p_WF.x, 0.55);
  EXPECT_EQ(got->head.p_WF.z, -0.02);
  EXPECT_EQ(got->head.result, surefoot_PROBE_COLLAPSED);
  EXPECT_EQ(got->head.displacement, 0.045);
  ASSERT_EQ(got->envelope.size(), 3u);
  EXPECT_EQ(got->envelope[1].x, 5.0);
  EXPECT_EQ(got->envelope[2].z, 150.0);
  ASSERT_EQ(got->alternatives.size(), 2u);
  EXPECT_EQ(got->alternatives[1].x, 0.475);
}

TEST_F(RoundTripTest, Event) {
  surefoot_Event event{};
  event.stamp_ns = 9;
  event.kind = surefoot_EVENT_COLLAPSE_DETECTED;
  event.mode = surefoot_MODE_WALKING;
  event.leg = 1;
  event.faults = 0;
  CopyText("leg FL: foothold collapsed (4.5 cm)", event.text);
  const auto got = SendAndReceive(event, EventQos(robot_), Same<surefoot_Event>);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->stamp_ns, 9);
  EXPECT_EQ(got->kind, surefoot_EVENT_COLLAPSE_DETECTED);
  EXPECT_EQ(got->mode, surefoot_MODE_WALKING);
  EXPECT_EQ(got->leg, 1);
  EXPECT_STREQ(got->text, "leg FL: foothold collapsed (4.5 cm)");
}

struct MapCopy {
  surefoot_ElevationMap head;
  std::vector<float> heights;
};

MapCopy CopyMap(const surefoot_ElevationMap& map) {
  MapCopy copy{map, std::vector<float>(map.heights._buffer, map.heights._buffer + map.heights._length)};
  copy.head.heights = {};
  return copy;
}

TEST_F(RoundTripTest, ElevationMapOfTheLargestSize) {
  // 256 x 256 float cells, about 256 KiB: fragmented on the wire, delivered whole.
  std::vector<float> heights(surefoot_MAX_MAP_CELLS);
  for (std::size_t i = 0; i < heights.size(); ++i) heights[i] = 0.001f * static_cast<float>(i % 1000);
  heights[17] = std::numeric_limits<float>::quiet_NaN();
  surefoot_ElevationMap map{};
  map.stamp_ns = 3;
  map.sequence_number = 4;
  map.resolution = 0.02;
  map.origin_W[0] = -2.55;
  map.origin_W[1] = -2.55;
  map.rows = 256;
  map.cols = 256;
  map.heights = {static_cast<std::uint32_t>(heights.size()), static_cast<std::uint32_t>(heights.size()),
                 heights.data(), false};
  const auto got = SendAndReceive(map, ElevationMapQos(robot_), CopyMap);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->head.resolution, 0.02);
  EXPECT_EQ(got->head.origin_W[0], -2.55);
  EXPECT_EQ(got->head.rows, 256u);
  EXPECT_EQ(got->head.cols, 256u);
  EXPECT_EQ(got->head.sequence_number, 4u);
  ASSERT_EQ(got->heights.size(), heights.size());
  EXPECT_TRUE(std::isnan(got->heights[17]));
  EXPECT_EQ(got->heights[999], heights[999]);
  EXPECT_EQ(got->heights[65535], heights[65535]);
}

TEST_F(RoundTripTest, ElevationMapLongerThanItsBoundIsNotWritten) {
  std::vector<float> heights(surefoot_MAX_MAP_CELLS + 1, 0.0f);
  surefoot_ElevationMap map{};
  map.heights = {static_cast<std::uint32_t>(heights.size()), static_cast<std::uint32_t>(heights.size()),
                 heights.data(), false};
  const Topic<surefoot_ElevationMap> topic(sender_);
  const Writer<surefoot_ElevationMap> writer(sender_, topic, ElevationMapQos(robot_));
  EXPECT_LT(writer.Write(map), 0);
}

TEST_F(RoundTripTest, ReaderInAnotherPartitionGetsNothing) {
  const Topic<surefoot_Event> sender_topic(sender_);
  const Topic<surefoot_Event> receiver_topic(receiver_);
  const Reader<surefoot_Event> other_robot(receiver_, receiver_topic, EventQos(robot_ + "-other"));
  const Reader<surefoot_Event> this_robot(receiver_, receiver_topic, EventQos(robot_));
  const Writer<surefoot_Event> writer(sender_, sender_topic, EventQos(robot_));
  ASSERT_TRUE(writer.WaitForReaders(1, seconds(5)));
  ASSERT_TRUE(this_robot.WaitForWriters(1, seconds(5)));
  surefoot_Event event{};
  ASSERT_EQ(writer.Write(event), DDS_RETCODE_OK);
  int received = 0;
  for (int attempt = 0; attempt < 50 && received == 0; ++attempt) {
    received = this_robot.TakeEach([](const surefoot_Event&, const dds_sample_info_t&) {});
    if (received == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(received, 1);
  EXPECT_EQ(other_robot.MatchedWriters(), 0);
  EXPECT_EQ(other_robot.TakeEach([](const surefoot_Event&, const dds_sample_info_t&) {}), 0);
}

}  // namespace
}  // namespace surefoot::dds
