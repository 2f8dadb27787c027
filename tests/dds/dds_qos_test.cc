// The QoS of Surefoot's topics as the daemon relies on them, over loopback between two domains:
// the command writer's liveliness (lost when its participant goes or its lease lapses), the
// lease a command reader accepts, late-joining reply readers, latest-only telemetry.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "idl/dds_topics.h"
#include "tests/dds/dds_test_env.h"

namespace surefoot::dds {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

template <typename Predicate>
bool Eventually(Predicate done, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

// The daemon's side: a command reader whose listener counts the writers alive.
class QosTest : public ::testing::Test {
 protected:
  QosTest()
      : robot_(testing::UniqueRobotName("qos")),
        daemon_domain_(1),
        operator_domain_(2),
        daemon_(daemon_domain_.id()),
        command_topic_(daemon_) {
    listener_.OnLivelinessChanged([this](const dds_liveliness_changed_status_t& status) {
      alive_.store(static_cast<int>(status.alive_count));
    });
    // Each refusal is reported on its own (tests running in parallel cause partition ones).
    listener_.OnRequestedIncompatibleQos([this](const dds_requested_incompatible_qos_status_t& status) {
      if (status.last_policy_id == DDS_LIVELINESS_QOS_POLICY_ID) refused_for_liveliness_.store(true);
    });
    reader_ = std::make_unique<Reader<surefoot_Command>>(
        daemon_, command_topic_, CommandReaderQos(robot_, kDefaultMaxOperatorLease), &listener_);
  }

  // Whether the daemon's reader has refused a writer for its liveliness QoS.
  bool RefusedForLiveliness() const { return refused_for_liveliness_.load(); }

  struct Operator {
    Participant participant;
    Topic<surefoot_Command> topic;
    Writer<surefoot_Command> writer;
    Operator(dds_domainid_t domain, const std::string& robot, std::chrono::nanoseconds lease)
        : participant(domain), topic(participant), writer(participant, topic, CommandWriterQos(robot, lease)) {}
  };

  std::string robot_;
  testing::LoopbackDomain daemon_domain_;
  testing::LoopbackDomain operator_domain_;
  Participant daemon_;
  Topic<surefoot_Command> command_topic_;
  Listener listener_;
  std::atomic<int> alive_{0};
  std::atomic<bool> refused_for_liveliness_{false};
  std::unique_ptr<Reader<surefoot_Command>> reader_;
};

TEST_F(QosTest, OperatorIsAliveAfterItsFirstCommand) {
  Operator op(operator_domain_.id(), robot_, kDefaultOperatorLease);
  ASSERT_TRUE(op.writer.WaitForReaders(1, seconds(5)));
  surefoot_Command command{};
  ASSERT_EQ(op.writer.Write(command), DDS_RETCODE_OK);
  EXPECT_TRUE(Eventually([&] { return alive_.load() == 1; }, seconds(2)));
}

TEST_F(QosTest, LivelinessIsLostWhenTheOperatorsParticipantIsDeleted) {
  auto op = std::make_unique<Operator>(operator_domain_.id(), robot_, seconds(1));
  ASSERT_TRUE(op->writer.WaitForReaders(1, seconds(5)));
  surefoot_Command command{};
  ASSERT_EQ(op->writer.Write(command), DDS_RETCODE_OK);
  ASSERT_TRUE(Eventually([&] { return alive_.load() == 1; }, seconds(2)));
  op.reset();
  EXPECT_TRUE(Eventually([&] { return alive_.load() == 0; }, seconds(2)));
}

TEST_F(QosTest, LivelinessIsLostWhenTheLeaseLapses) {
  Operator op(operator_domain_.id(), robot_, milliseconds(200));
  ASSERT_TRUE(op.writer.WaitForReaders(1, seconds(5)));
  surefoot_Command command{};
  ASSERT_EQ(op.writer.Write(command), DDS_RETCODE_OK);
  ASSERT_TRUE(Eventually([&] { return alive_.load() == 1; }, seconds(2)));
  // The operator's participant still exists but asserts nothing more (a frozen client).
  const auto frozen = std::chrono::steady_clock::now();
  ASSERT_TRUE(Eventually([&] { return alive_.load() == 0; }, seconds(3)));
  EXPECT_GE(std::chrono::steady_clock::now() - frozen, milliseconds(100));
}

TEST_F(QosTest, LivelinessHoldsWhileTheOperatorAssertsIt) {
  Operator op(operator_domain_.id(), robot_, milliseconds(200));
  ASSERT_TRUE(op.writer.WaitForReaders(1, seconds(5)));
  surefoot_Command command{};
  ASSERT_EQ(op.writer.Write(command), DDS_RETCODE_OK);
  ASSERT_TRUE(Eventually([&] { return alive_.load() == 1; }, seconds(2)));
  bool stayed_alive = true;
  for (int i = 0; i < 20; ++i) {  // 1 s, five leases
    op.participant.AssertLiveliness();
    std::this_thread::sleep_for(milliseconds(50));
    stayed_alive = stayed_alive && alive_.load() == 1;
  }
  EXPECT_TRUE(stayed_alive);
}

TEST_F(QosTest, CommandReaderRefusesWriterWithALongerLease) {
  Operator slack(operator_domain_.id(), robot_, seconds(5));  // longer than the reader's 1 s
  EXPECT_TRUE(Eventually([&] { return RefusedForLiveliness(); }, seconds(5)));
  EXPECT_EQ(slack.writer.MatchedReaders(), 0);
}

TEST_F(QosTest, CommandReaderRefusesAutomaticLiveliness) {
  Participant participant(operator_domain_.id());
  Topic<surefoot_Command> topic(participant);
  Qos automatic = CommandWriterQos(robot_, milliseconds(500));
  automatic.WithLiveliness(Liveliness::kAutomatic, milliseconds(500));
  Writer<surefoot_Command> writer(participant, topic, automatic);
  EXPECT_TRUE(Eventually([&] { return RefusedForLiveliness(); }, seconds(5)));
  EXPECT_EQ(writer.MatchedReaders(), 0);
}

TEST_F(QosTest, LateReplyReaderGetsRepliesWrittenBeforeItMatched) {
  const Topic<surefoot_Reply> daemon_topic(daemon_);
  const Writer<surefoot_Reply> writer(daemon_, daemon_topic, ReplyQos(robot_));
  surefoot_Reply reply{};
  reply.sequence_number = 3;
  ASSERT_EQ(writer.Write(reply), DDS_RETCODE_OK);
  Participant client(operator_domain_.id());
  const Topic<surefoot_Reply> client_topic(client);
  const Reader<surefoot_Reply> reader(client, client_topic, ReplyQos(robot_));
  std::uint64_t got = 0;
  EXPECT_TRUE(Eventually(
      [&] {
        reader.TakeEach([&](const surefoot_Reply& r, const dds_sample_info_t&) { got = r.sequence_number; });
        return got == 3;
      },
      seconds(5)));
}

TEST_F(QosTest, TelemetryReaderKeepsOnlyTheLatestSample) {
  const Topic<surefoot_Telemetry> daemon_topic(daemon_);
  const Writer<surefoot_Telemetry> writer(daemon_, daemon_topic, TelemetryQos(robot_));
  Participant client(operator_domain_.id());
  const Topic<surefoot_Telemetry> client_topic(client);
  const Reader<surefoot_Telemetry> reader(client, client_topic, TelemetryQos(robot_));
  ASSERT_TRUE(writer.WaitForReaders(1, seconds(5)));
  ASSERT_TRUE(reader.WaitForWriters(1, seconds(5)));
  surefoot_Telemetry telemetry{};
  for (std::uint64_t cycle = 1; cycle <= 5; ++cycle) {
    telemetry.cycle = cycle;
    ASSERT_EQ(writer.Write(telemetry), DDS_RETCODE_OK);
  }
  // Until the latest sample has arrived (read, not taken: on a loaded machine delivery takes
  // longer than any fixed wait), the reader's history holding one sample then, it replaced the
  // four before it.
  const auto latest_cycle = [&reader]() -> std::uint64_t {
    void* samples[1] = {nullptr};
    dds_sample_info_t infos[1];
    const dds_return_t n = dds_read(reader.handle(), samples, infos, 1, 1);
    std::uint64_t latest = 0;
    if (n > 0 && infos[0].valid_data) latest = static_cast<const surefoot_Telemetry*>(samples[0])->cycle;
    if (n > 0) dds_return_loan(reader.handle(), samples, n);
    return latest;
  };
  EXPECT_TRUE(Eventually([&] { return latest_cycle() == 5; }, seconds(5)));
  int taken = 0;
  std::uint64_t cycle = 0;
  reader.TakeEach([&](const surefoot_Telemetry& t, const dds_sample_info_t&) {
    ++taken;
    cycle = t.cycle;
  });
  EXPECT_EQ(taken, 1);
  EXPECT_EQ(cycle, 5u);
}

}  // namespace
}  // namespace surefoot::dds
