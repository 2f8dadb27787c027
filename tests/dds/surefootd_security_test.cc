// A real surefootd (--hal sim) with DDS Security on, as docs/dds-security.md runs it: the
// loopback configuration then config/dds/cyclonedds-security.xml in CYCLONEDDS_URI, the test
// PKI the build makes (scripts/dds-security-pki.sh --rogue) in SUREFOOT_DDS_PKI, and
// SUREFOOT_DDS_IDENTITY=daemon. The real surefootctl talks to it with the operator identity
// (commands), the monitor identity (reads only), without security, or with the rogue PKI's
// "operator" (a certificate of another CA). Raw writers of the test's own keep writing commands
// whether matched or not, to show that an unauthorised participant's commands never arrive.
//
// And surefootd started with an identity other than daemon, or one without files, stops at
// start-up naming the setting to check.
//
// What reaches the daemon is read from its log (surefootd's bridge logs one line per command it
// takes, accepted or refused) and from its shared-memory segment (the rt loop's mode).

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "daemon/shm_state.h"
#include "tests/testing/child_process.h"
#include "tests/dds/dds_test_env.h"
#include "tests/dds/surefootd_harness.h"
#include "tests/dds/test_operator.h"

namespace surefoot {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::ChildProcess;
using testing::ChildResult;
using testing::Contains;
using testing::Eventually;
using testing::JsonField;
using testing::RunProgram;

const std::string kSurefootd = SUREFOOTD;
const std::string kSurefootctl = SUREFOOTCTL;
const std::filesystem::path kPki = SUREFOOT_TEST_PKI;
const std::string kSecurityConfig =
    "file://" SUREFOOT_SOURCE_DIR "/config/dds/cyclonedds-security.xml";
const std::string kSecureUri = dds::testing::kLoopbackConfigUri + "," + kSecurityConfig;

// Who runs a program: the environment docs/dds-security.md gives each identity.
struct Identity {
  std::string name;            // operator, monitor, daemon; "" for no security
  std::filesystem::path pki = kPki;

  std::map<std::string, std::string> Environment() const {
    if (name.empty()) {
      return {{"CYCLONEDDS_URI", dds::testing::kLoopbackConfigUri},
              {"SUREFOOT_DDS_PKI", ""},
              {"SUREFOOT_DDS_IDENTITY", ""}};
    }
    return {{"CYCLONEDDS_URI", kSecureUri},
            {"SUREFOOT_DDS_PKI", pki.string()},
            {"SUREFOOT_DDS_IDENTITY", name}};
  }
};

const Identity kOperator{"operator"};
const Identity kMonitor{"monitor"};
const Identity kUnsecured{""};
const Identity kRogueOperator{"operator", kPki / "rogue"};

// The commands surefootd's bridge took, one per line of its log:
// "surefootd: dds: stand #1 from user@host (session 0x...): accepted: stand".
std::vector<std::string> CommandsLogged(const std::string& log) {
  static const std::regex kCommandLine("surefootd: dds: [a-z-]+ #[0-9]+ from .*");
  std::vector<std::string> lines;
  std::istringstream text(log);
  for (std::string line; std::getline(text, line);) {
    if (std::regex_match(line, kCommandLine)) lines.push_back(line);
  }
  return lines;
}

class SecureSurefootdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kPki / "rogue" / "operator" / "permissions.p7s"))
        << "no test PKI in " << kPki << " (the build's dds_test_pki target makes it)";
    robot_ = dds::testing::UniqueRobotName("secure-surefootd");
    segment_name_ = "/surefoot-test-sec-" + std::to_string(getpid());
    daemon_ = std::make_unique<ChildProcess>(
        testing::SurefootdSimArgs(kSurefootd, robot_, segment_name_),
        Identity{"daemon"}.Environment());
    // Every surefootctl run is a new participant: a handshake of its own before it matches.
    ASSERT_TRUE(Eventually([this] { return Status(kOperator).exit_code == 0; }, seconds(20)))
        << "surefootd did not answer the operator:\n" << Log();
    segment_.emplace(segment_name_);
  }

  void TearDown() override {
    if (!daemon_) return;
    daemon_->Signal(SIGTERM);
    const ChildResult result = daemon_->Wait(seconds(8));
    EXPECT_EQ(result.exit_code, 0) << result.err;
  }

  std::string Log() { return daemon_ ? daemon_->Peek().err : ""; }

  ChildResult Ctl(const Identity& who, std::vector<std::string> args, int timeout_s = 5) {
    std::vector<std::string> line{kSurefootctl, "--json", "--robot", robot_, "--timeout",
                                  std::to_string(timeout_s)};
    line.insert(line.end(), args.begin(), args.end());
    return RunProgram(line, seconds(timeout_s + 20), who.Environment());
  }
  ChildResult Status(const Identity& who) { return Ctl(who, {"status"}); }

  daemon::ControlMode Mode() const {
    daemon::DaemonState state;
    segment_->Read(&state);
    return state.mode;
  }

  // Writes a stand every 100 ms for 2 s from `op` (matched or not, so that a late match would
  // still deliver one) and returns the replies it got.
  static int StandsAnswered(dds::testing::TestOperator& op) {
    int replies = 0;
    for (int i = 0; i < 20; ++i) {
      op.commands.Write(op.Make(surefoot_CMD_STAND));
      std::this_thread::sleep_for(milliseconds(100));
      replies += op.replies.TakeEach([](const surefoot_Reply&, const dds_sample_info_t&) {});
    }
    return replies;
  }

  // After unauthorised commands: the operator's stand is the first command the daemon took
  // (and the only one it logged), and the robot stands.
  void ExpectOnlyTheOperatorsStandArrives() {
    const ChildResult stand = Ctl(kOperator, {"stand"});
    EXPECT_EQ(stand.exit_code, 0) << stand.out << stand.err;
    EXPECT_EQ(JsonField(stand.out, "command_id"), "1") << stand.out;
    EXPECT_TRUE(Eventually([this] { return Mode() == daemon::ControlMode::kBalancing; }, seconds(8)))
        << Log();
    const std::vector<std::string> logged = CommandsLogged(Log());
    ASSERT_EQ(logged.size(), 1u) << Log();
    EXPECT_TRUE(Contains(logged[0], "accepted: stand")) << logged[0];
  }

  std::string robot_;
  std::string segment_name_;
  std::unique_ptr<ChildProcess> daemon_;
  std::optional<daemon::ShmStateReader> segment_;
};

TEST_F(SecureSurefootdTest, OperatorStandIsAcceptedAndTheRobotStands) {
  const ChildResult stand = Ctl(kOperator, {"stand"});
  EXPECT_EQ(stand.exit_code, 0) << stand.out << stand.err;
  EXPECT_EQ(JsonField(stand.out, "accepted"), "true") << stand.out;
  EXPECT_TRUE(Eventually([this] { return Mode() == daemon::ControlMode::kBalancing; }, seconds(8)))
      << Log();
  const ChildResult status = Status(kOperator);
  EXPECT_EQ(JsonField(status.out, "mode"), "STANDING") << status.out;
  EXPECT_EQ(JsonField(status.out, "applied_command_id"), "1") << status.out;
}

TEST_F(SecureSurefootdTest, MonitorStandExitsWithTheSecurityCodeAndChangesNothing) {
  const ChildResult stand = Ctl(kMonitor, {"stand"});
  EXPECT_EQ(stand.exit_code, 4) << stand.out << stand.err;
  EXPECT_EQ(JsonField(stand.out, "error"), "not-allowed-by-security") << stand.out;
  EXPECT_TRUE(Contains(stand.err, "this DDS identity's permissions do not allow it")) << stand.err;
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(Mode(), daemon::ControlMode::kDamping);
  EXPECT_TRUE(CommandsLogged(Log()).empty()) << Log();
  EXPECT_EQ(JsonField(Status(kMonitor).out, "applied_command_id"), "0");
}

TEST_F(SecureSurefootdTest, UnsecuredSurefootctlFindsNoDaemonAndChangesNothing) {
  const ChildResult stand = Ctl(kUnsecured, {"stand"}, 3);
  EXPECT_EQ(stand.exit_code, 3) << stand.out << stand.err;
  EXPECT_EQ(JsonField(stand.out, "error"), "timeout") << stand.out;
  EXPECT_EQ(Mode(), daemon::ControlMode::kDamping);
  EXPECT_TRUE(CommandsLogged(Log()).empty()) << Log();
}

TEST_F(SecureSurefootdTest, RogueOperatorSurefootctlFindsNoDaemonAndChangesNothing) {
  const ChildResult stand = Ctl(kRogueOperator, {"stand"}, 3);
  EXPECT_EQ(stand.exit_code, 3) << stand.out << stand.err;
  EXPECT_EQ(JsonField(stand.out, "error"), "timeout") << stand.out;
  EXPECT_EQ(Mode(), daemon::ControlMode::kDamping);
  EXPECT_TRUE(CommandsLogged(Log()).empty()) << Log();
}

TEST_F(SecureSurefootdTest, UnsecuredWritersCommandsNeverArriveWhileTheOperatorsDo) {
  const dds::testing::LoopbackDomain plain_domain(1);
  dds::testing::TestOperator plain(plain_domain.id(), robot_);
  EXPECT_EQ(StandsAnswered(plain), 0);
  EXPECT_EQ(plain.commands.MatchedReaders(), 0);
  EXPECT_EQ(Mode(), daemon::ControlMode::kDamping);
  ExpectOnlyTheOperatorsStandArrives();
}

TEST_F(SecureSurefootdTest, RogueOperatorsCommandsNeverArriveWhileTheOperatorsDo) {
  // Cyclone expands these when the domain is created.
  setenv("SUREFOOT_DDS_PKI", kRogueOperator.pki.c_str(), 1);
  setenv("SUREFOOT_DDS_IDENTITY", kRogueOperator.name.c_str(), 1);
  const dds::testing::LoopbackDomain rogue_domain(2, kSecurityConfig);
  dds::testing::TestOperator rogue(rogue_domain.id(), robot_);  // its own CAs accept it locally
  EXPECT_EQ(StandsAnswered(rogue), 0);
  EXPECT_EQ(rogue.commands.MatchedReaders(), 0);
  EXPECT_EQ(Mode(), daemon::ControlMode::kDamping);
  ExpectOnlyTheOperatorsStandArrives();
}

TEST_F(SecureSurefootdTest, MonitorReadsTheStatus) {
  const ChildResult status = Status(kMonitor);
  EXPECT_EQ(status.exit_code, 0) << status.out << status.err;
  EXPECT_EQ(JsonField(status.out, "robot"), robot_) << status.out;
  EXPECT_EQ(JsonField(status.out, "mode"), "DAMPED") << status.out;
}

TEST_F(SecureSurefootdTest, MonitorWatchesTheOperatorsStand) {
  ASSERT_EQ(Ctl(kOperator, {"stand"}).exit_code, 0);
  ASSERT_TRUE(Eventually([this] { return Mode() == daemon::ControlMode::kBalancing; }, seconds(8)))
      << Log();
  const ChildResult watch = Ctl(kMonitor, {"watch", "--rate", "10", "--count", "3"});
  EXPECT_EQ(watch.exit_code, 0) << watch.out << watch.err;
  int standing = 0;
  std::istringstream lines(watch.out);
  for (std::string line; std::getline(lines, line);) {
    if (JsonField(line, "type") == "telemetry" && JsonField(line, "mode") == "STANDING") ++standing;
  }
  EXPECT_EQ(standing, 3) << watch.out;
}

// surefootd with another identity than daemon, or none the PKI has, stops at start-up and says
// which setting to check.
ChildResult RunSurefootdAs(const Identity& who) {
  const std::string robot = dds::testing::UniqueRobotName("misconfigured");
  return RunProgram(testing::SurefootdSimArgs(kSurefootd, robot, "/surefoot-test-sec-bad-" +
                                                                     std::to_string(getpid())),
                    seconds(20), who.Environment());
}

TEST(SurefootdSecurityConfigTest, TheMonitorIdentityStopsTheDaemonNamingTheDaemonIdentity) {
  const ChildResult result = RunSurefootdAs(kMonitor);
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.err, "Not Allowed By Security (this DDS identity's permissions do not "
                                   "allow the daemon's topics: run surefootd with "
                                   "SUREFOOT_DDS_IDENTITY=daemon"))
      << result.err;
}

TEST(SurefootdSecurityConfigTest, AnIdentityWithoutFilesStopsTheDaemonNamingTheSettings) {
  const ChildResult result = RunSurefootdAs(Identity{"nobody"});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.err, (kPki / "nobody" / "cert.pem").string())) << result.err;
  EXPECT_TRUE(Contains(result.err, "dds_create_participant failed: Error (check CYCLONEDDS_URI and, "
                                   "with DDS Security, SUREFOOT_DDS_PKI and SUREFOOT_DDS_IDENTITY"))
      << result.err;
}

}  // namespace
}  // namespace surefoot
