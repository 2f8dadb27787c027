// DDS Security with the test PKI of scripts/dds-security-pki.sh (made at build time) and the shipped
// config/dds/cyclonedds-security.xml: only the operator certificate can command; a monitor
// reads telemetry but cannot even create a command writer; a participant with a certificate
// and permissions of its own CAs, or without security, never gets a command through.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "daemon/dds_bridge.h"
#include "idl/dds_topics.h"
#include "tests/testing/child_process.h"
#include "tests/dds/dds_test_env.h"
#include "tests/dds/fake_robot.h"

namespace surefoot::dds {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

const std::string kSecurityConfig =
    "file://" SUREFOOT_SOURCE_DIR "/config/dds/cyclonedds-security.xml";

template <typename Predicate>
bool Eventually(Predicate done, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

const std::filesystem::path kPki = SUREFOOT_TEST_PKI;

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kPki / "rogue" / "operator" / "permissions.p7s"))
        << "no test PKI in " << kPki << " (the build's dds_test_pki target makes it)";
    robot_ = testing::UniqueRobotName("secure");
  }

  // A domain whose participants hold `identity` of the project's PKI (or of the rogue one).
  // Cyclone expands SUREFOOT_DDS_PKI and SUREFOOT_DDS_IDENTITY when the domain is created.
  std::unique_ptr<testing::LoopbackDomain> SecureDomain(dds_domainid_t id, const std::string& identity,
                                                        bool rogue = false) {
    setenv("SUREFOOT_DDS_PKI", (rogue ? kPki / "rogue" : kPki).c_str(), 1);
    setenv("SUREFOOT_DDS_IDENTITY", identity.c_str(), 1);
    return std::make_unique<testing::LoopbackDomain>(id, kSecurityConfig);
  }

  // The daemon's side: a command reader; returns the commands that arrive within `wait`.
  static int CommandsArriving(const Reader<surefoot_Command>& reader, std::chrono::nanoseconds wait) {
    int count = 0;
    const auto deadline = std::chrono::steady_clock::now() + wait;
    while (std::chrono::steady_clock::now() < deadline) {
      count += reader.TakeEach([](const surefoot_Command&, const dds_sample_info_t&) {});
      std::this_thread::sleep_for(milliseconds(10));
    }
    return count;
  }

  // Writes a command every 50 ms for `duration` (so that a late match would still deliver).
  static void KeepWriting(const Writer<surefoot_Command>& writer, std::chrono::nanoseconds duration) {
    surefoot_Command command{};
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      ++command.sequence_number;
      writer.Write(command);
      std::this_thread::sleep_for(milliseconds(50));
    }
  }

  std::string robot_;
};

TEST_F(SecurityTest, OperatorsCommandsArrive) {
  auto daemon_domain = SecureDomain(1, "daemon");
  auto operator_domain = SecureDomain(2, "operator");
  Participant daemon(daemon_domain->id());
  Participant op(operator_domain->id());
  const Topic<surefoot_Command> daemon_topic(daemon);
  const Topic<surefoot_Command> operator_topic(op);
  const Reader<surefoot_Command> reader(daemon, daemon_topic, CommandReaderQos(robot_, seconds(1)));
  const Writer<surefoot_Command> writer(op, operator_topic, CommandWriterQos(robot_, milliseconds(500)));
  ASSERT_TRUE(writer.WaitForReaders(1, seconds(10)));
  surefoot_Command command{};
  command.sequence_number = 1;
  ASSERT_EQ(writer.Write(command), DDS_RETCODE_OK);
  EXPECT_TRUE(Eventually([&] { return reader.TakeEach([](const surefoot_Command&, const dds_sample_info_t&) {}) == 1; },
                         seconds(5)));
}

TEST_F(SecurityTest, MonitorCannotCreateACommandWriter) {
  auto monitor_domain = SecureDomain(3, "monitor");
  Participant monitor(monitor_domain->id());
  try {
    const Topic<surefoot_Command> topic(monitor);
    const Writer<surefoot_Command> writer(monitor, topic, CommandWriterQos(robot_, milliseconds(500)));
    FAIL() << "the monitor made a command writer";
  } catch (const DdsError& error) {
    EXPECT_EQ(error.code(), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) << error.what();
  }
}

TEST_F(SecurityTest, MonitorReadsTelemetry) {
  auto daemon_domain = SecureDomain(1, "daemon");
  auto monitor_domain = SecureDomain(3, "monitor");
  Participant daemon(daemon_domain->id());
  Participant monitor(monitor_domain->id());
  const Topic<surefoot_Telemetry> daemon_topic(daemon);
  const Topic<surefoot_Telemetry> monitor_topic(monitor);
  const Writer<surefoot_Telemetry> writer(daemon, daemon_topic, TelemetryQos(robot_));
  const Reader<surefoot_Telemetry> reader(monitor, monitor_topic, TelemetryQos(robot_));
  ASSERT_TRUE(writer.WaitForReaders(1, seconds(10)));
  surefoot_Telemetry telemetry{};
  telemetry.cycle = 1234;
  std::uint64_t got = 0;
  EXPECT_TRUE(Eventually(
      [&] {
        writer.Write(telemetry);  // best effort: repeat until one arrives
        reader.TakeEach([&](const surefoot_Telemetry& t, const dds_sample_info_t&) { got = t.cycle; });
        return got == 1234;
      },
      seconds(5)));
}

TEST_F(SecurityTest, RogueOperatorsCommandsNeverArrive) {
  auto daemon_domain = SecureDomain(1, "daemon");
  auto operator_domain = SecureDomain(2, "operator");
  auto rogue_domain = SecureDomain(4, "operator", /*rogue=*/true);
  Participant daemon(daemon_domain->id());
  Participant op(operator_domain->id());
  Participant rogue(rogue_domain->id());  // its own CAs accept it locally
  const Topic<surefoot_Command> daemon_topic(daemon);
  const Topic<surefoot_Command> operator_topic(op);
  const Topic<surefoot_Command> rogue_topic(rogue);
  const Reader<surefoot_Command> reader(daemon, daemon_topic, CommandReaderQos(robot_, seconds(1)));
  const Writer<surefoot_Command> rogue_writer(rogue, rogue_topic, CommandWriterQos(robot_, milliseconds(500)));
  const Writer<surefoot_Command> writer(op, operator_topic, CommandWriterQos(robot_, milliseconds(500)));
  ASSERT_TRUE(writer.WaitForReaders(1, seconds(10)));  // the daemon is there and listening
  KeepWriting(rogue_writer, seconds(2));
  EXPECT_EQ(CommandsArriving(reader, milliseconds(200)), 0);
  EXPECT_EQ(rogue_writer.MatchedReaders(), 0);
}

TEST_F(SecurityTest, UnsecuredParticipantsCommandsNeverArrive) {
  auto daemon_domain = SecureDomain(1, "daemon");
  auto operator_domain = SecureDomain(2, "operator");
  const testing::LoopbackDomain plain_domain(5);
  Participant daemon(daemon_domain->id());
  Participant op(operator_domain->id());
  Participant plain(plain_domain.id());
  const Topic<surefoot_Command> daemon_topic(daemon);
  const Topic<surefoot_Command> operator_topic(op);
  const Topic<surefoot_Command> plain_topic(plain);
  const Reader<surefoot_Command> reader(daemon, daemon_topic, CommandReaderQos(robot_, seconds(1)));
  const Writer<surefoot_Command> plain_writer(plain, plain_topic, CommandWriterQos(robot_, milliseconds(500)));
  const Writer<surefoot_Command> writer(op, operator_topic, CommandWriterQos(robot_, milliseconds(500)));
  ASSERT_TRUE(writer.WaitForReaders(1, seconds(10)));
  KeepWriting(plain_writer, seconds(2));
  EXPECT_EQ(CommandsArriving(reader, milliseconds(200)), 0);
}

// The whole path: a secure bridge answers the operator and never hears the rogue.
TEST_F(SecurityTest, SecureBridgeObeysOnlyTheOperator) {
  auto daemon_domain = SecureDomain(1, "daemon");
  auto operator_domain = SecureDomain(2, "operator");
  auto rogue_domain = SecureDomain(4, "operator", /*rogue=*/true);
  daemon::testing::FakeRobot robot;
  daemon::BridgeConfig config;
  config.robot = robot_;
  config.domain = daemon_domain->id();
  config.log = false;
  daemon::DdsBridge bridge(config, robot.Hooks());
  bridge.Start();

  struct Client {
    Participant participant;
    Topic<surefoot_Command> command_topic{participant};
    Topic<surefoot_Reply> reply_topic{participant};
    Writer<surefoot_Command> writer;
    Reader<surefoot_Reply> replies;
    Client(dds_domainid_t domain, const std::string& robot)
        : participant(domain),
          writer(participant, command_topic, CommandWriterQos(robot, milliseconds(500))),
          replies(participant, reply_topic, ReplyQos(robot)) {}
    surefoot_Command Stand(std::uint64_t session) const {
      surefoot_Command command{};
      command.session = session;
      command.sequence_number = 1;
      command.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
      command.kind = surefoot_CMD_STAND;
      return command;
    }
  };
  Client rogue(rogue_domain->id(), robot_);
  Client op(operator_domain->id(), robot_);

  ASSERT_TRUE(op.writer.WaitForReaders(1, seconds(10)));
  ASSERT_TRUE(op.replies.WaitForWriters(1, seconds(10)));
  ASSERT_EQ(rogue.writer.Write(rogue.Stand(666)), DDS_RETCODE_OK);
  ASSERT_EQ(op.writer.Write(op.Stand(1)), DDS_RETCODE_OK);
  std::optional<surefoot_Reply> reply;
  ASSERT_TRUE(Eventually(
      [&] {
        op.replies.TakeEach([&](const surefoot_Reply& r, const dds_sample_info_t&) { reply = r; });
        return reply.has_value();
      },
      seconds(5)));
  EXPECT_TRUE(reply->accepted) << reply->text;
  EXPECT_EQ(reply->session, 1u);
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(bridge.stats().commands_received, 1u);  // the rogue's stand never arrived
  ASSERT_EQ(robot.received().size(), 1u);
  EXPECT_EQ(robot.received().front().session, 1u);
}

// surefootctl with the shipped security configuration against a secure bridge.
class SecureSurefootctlTest : public SecurityTest {
 protected:
  void SetUp() override {
    SecurityTest::SetUp();
    if (HasFatalFailure()) return;
    daemon_domain_ = SecureDomain(1, "daemon");
    config_.robot = robot_;
    config_.domain = daemon_domain_->id();
    config_.log = false;
    bridge_ = std::make_unique<daemon::DdsBridge>(config_, robot_double_.Hooks());
    bridge_->Start();
  }
  void TearDown() override { bridge_.reset(); }

  surefoot::testing::ChildResult Ctl(const std::string& identity, std::initializer_list<std::string> args) {
    std::vector<std::string> argv = {SUREFOOTCTL, "--robot", robot_, "--timeout", "10"};
    argv.insert(argv.end(), args);
    return surefoot::testing::RunProgram(
        argv, seconds(30),
        {{"CYCLONEDDS_URI", testing::kLoopbackConfigUri + "," + kSecurityConfig},
         {"SUREFOOT_DDS_PKI", kPki.string()},
         {"SUREFOOT_DDS_IDENTITY", identity}});
  }

  std::unique_ptr<testing::LoopbackDomain> daemon_domain_;
  daemon::BridgeConfig config_;
  daemon::testing::FakeRobot robot_double_;
  std::unique_ptr<daemon::DdsBridge> bridge_;
};

TEST_F(SecureSurefootctlTest, OperatorIdentityCommands) {
  const auto result = Ctl("operator", {"stand"});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_EQ(result.out, "stand: accepted: stand (mode now STANDING_UP)\n");
}

TEST_F(SecureSurefootctlTest, MonitorIdentityCannotCommand) {
  const auto result = Ctl("monitor", {"stand"});
  EXPECT_EQ(result.exit_code, 4) << result.out << result.err;
  EXPECT_NE(result.err.find("this DDS identity's permissions do not allow it"), std::string::npos)
      << result.err;
  EXPECT_TRUE(robot_double_.received().empty());
}

TEST_F(SecureSurefootctlTest, MonitorIdentityReadsTheStatus) {
  const auto result = Ctl("monitor", {"status"});
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_NE(result.out.find("robot " + robot_ + ": DAMPED"), std::string::npos) << result.out;
}

}  // namespace
}  // namespace surefoot::dds
