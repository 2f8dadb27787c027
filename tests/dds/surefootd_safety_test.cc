// The safety of surefootd's command path, against a real `surefootd --hal sim` over loopback DDS,
// with the real surefootctl and hostile participants of the test's own:
//  - an e-stop gets through, and is latched by the rt loop in the first cycle that starts after
//    its arrival, under a flood of 10 000 commands/s from 64 hostile sessions while nobody reads
//    the daemon's stderr (its log must not stall the intake); the same for the walking operator's
//    stop;
//  - a burst of accepted commands is carried out in order (none merged away), and a walk right
//    after an e-stop is refused;
//  - every field is used or refused: a walk speed the crawl cannot walk at, a target without a
//    position estimate;
//  - surefootctl waits for the daemon's own command reader, not any reader of the topic;
//  - one controller per robot; the state segment 0640, surviving truncation, stale after a kill,
//    and another user's segment a clear error.
// Each test starts its own daemon in a partition of its own.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <regex>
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

// A hostile participant: `sessions` writers (one session each) sending commands the daemon
// refuses in every mode (a walk at a NaN speed), `rate_hz` in all, in bursts every millisecond,
// until destroyed.
class Flood {
 public:
  Flood(dds_domainid_t domain, const std::string& robot, int sessions, int rate_hz)
      : participant_(domain), topic_(participant_) {
    for (int i = 0; i < sessions; ++i) {
      writers_.push_back(std::make_unique<dds::Writer<surefoot_Command>>(
          participant_, topic_, dds::CommandWriterQos(robot, milliseconds(500))));
    }
    thread_ = std::thread([this, rate_hz] { Run(rate_hz); });
  }
  Flood(const Flood&) = delete;
  Flood& operator=(const Flood&) = delete;
  ~Flood() {
    running_ = false;
    thread_.join();
  }
  std::uint64_t sent() const { return sent_.load(); }
  bool Matched() const {
    for (const auto& writer : writers_) {
      if (!writer->WaitForReaders(1, seconds(5))) return false;
    }
    return true;
  }

 private:
  void Run(int rate_hz) {
    const int per_ms = std::max(1, rate_hz / 1000);
    std::vector<std::uint64_t> sequence(writers_.size(), 0);
    auto next = std::chrono::steady_clock::now();
    std::size_t n = 0;
    while (running_) {
      for (int i = 0; i < per_ms; ++i, ++n) {
        const std::size_t w = n % writers_.size();
        surefoot_Command command{};
        command.session = 0xbad0000 + w;
        command.sequence_number = ++sequence[w];
        command.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
        command.kind = surefoot_CMD_WALK;
        command.walk.speed = std::nan("");  // refused: not finite
        dds::CopyText("hostile@localhost", command.origin);
        if (writers_[w]->Write(command) == DDS_RETCODE_OK) sent_.fetch_add(1);
      }
      next += milliseconds(1);
      std::this_thread::sleep_until(next);
    }
  }

  dds::Participant participant_;
  dds::Topic<surefoot_Command> topic_;
  std::vector<std::unique_ptr<dds::Writer<surefoot_Command>>> writers_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> sent_{0};
  std::thread thread_;
};

class SurefootdSafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = dds::testing::UniqueRobotName("safety");
    segment_name_ = "/surefoot-test-safety-" + std::to_string(getpid()) + "-" +
                    std::to_string(++counter_);
    shm_unlink(segment_name_.c_str());
  }

  void TearDown() override {
    segment_.reset();
    if (daemon_) {
      daemon_->Signal(SIGTERM);
      const ChildResult result = daemon_->Wait(seconds(10));
      EXPECT_EQ(result.exit_code, 0) << result.err.substr(result.err.size() > 4000 ? result.err.size() - 4000 : 0);
    }
    shm_unlink(segment_name_.c_str());
  }

  void StartDaemon() {
    daemon_ = std::make_unique<ChildProcess>(
        testing::SurefootdSimArgs(kSurefootd, robot_, segment_name_));
    ASSERT_TRUE(Eventually([this] { return Ctl({"status"}).exit_code == 0; }, seconds(15)))
        << "surefootd did not answer:\n" << daemon_->Peek().err;
    segment_.emplace(segment_name_);
  }

  ChildResult Ctl(std::vector<std::string> args, double timeout_s = 2.0) {
    std::vector<std::string> line{kSurefootctl, "--json", "--robot", robot_, "--timeout",
                                  std::to_string(timeout_s)};
    line.insert(line.end(), args.begin(), args.end());
    return RunProgram(line, seconds(20));
  }

  daemon::DaemonState State() const {
    daemon::DaemonState state;
    segment_->Read(&state);
    return state;
  }

  void StandUp() {
    const ChildResult stand = Ctl({"stand"});
    ASSERT_EQ(stand.exit_code, 0) << stand.out << stand.err;
    ASSERT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kBalancing; },
                           seconds(10)));
  }

  static inline int counter_ = 0;
  std::string robot_;
  std::string segment_name_;
  std::unique_ptr<ChildProcess> daemon_;
  std::optional<daemon::ShmStateReader> segment_;
  dds::testing::LoopbackDomain domain_{3};
};

// "k after the cycle completed when it arrived": the rt cycle that latched it, counted from the
// last cycle completed at its arrival. 1: the next cycle; 2: the cycle in progress at its arrival
// had read the request counters already, so the one after it. Either is within one rt period.
int CyclesAfterArrival(const std::string& text) {
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("rt cycle ([0-9]+),? \\(?([0-9]+) after"))) {
    return -1;
  }
  return std::stoi(match[2].str());
}

TEST_F(SurefootdSafetyTest, EStopUnderAFloodFrom64HostileSessionsIsLatchedWithinOneRtCycle) {
  StartDaemon();
  StandUp();
  // The daemon's stderr is not read from here on (a full pipe: a slow journald).
  Flood flood(domain_.id(), robot_, 64, 10000);
  ASSERT_TRUE(flood.Matched());
  const std::uint64_t start = flood.sent();
  const auto start_time = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(seconds(1));
  const std::uint64_t before = flood.sent();
  const double rate = static_cast<double>(before - start) /
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  const ChildResult estop = Ctl({"estop"}, 3.0);
  const std::uint64_t during = flood.sent() - before;
  EXPECT_EQ(estop.exit_code, 0) << estop.out << estop.err;
  EXPECT_EQ(JsonField(estop.out, "accepted"), "true") << estop.out;
  const int cycles = CyclesAfterArrival(JsonField(estop.out, "text"));
  EXPECT_GE(cycles, 0) << estop.out;
  EXPECT_LE(cycles, 2) << estop.out;
  const daemon::DaemonState state = State();
  EXPECT_TRUE(state.safety.damping);
  EXPECT_EQ(state.safety.reason, daemon::Fault::kEStop);
  EXPECT_GE(state.estops_taken, 1u);
  // The flood really ran (at half its rate at least, on a loaded machine) and went on while the
  // e-stop went through.
  EXPECT_GT(rate, 5000.0) << "the flood ran at " << rate << " commands/s";
  EXPECT_GT(during, 0u);
  std::printf("e-stop under a flood of %.0f commands/s (%llu during the e-stop's run): %s\n", rate,
              static_cast<unsigned long long>(during), JsonField(estop.out, "text").c_str());
}

TEST_F(SurefootdSafetyTest, TheWalkingOperatorsStopUnderAFloodStopsTheWalk) {
  StartDaemon();
  StandUp();
  ChildProcess walk({kSurefootctl, "--json", "--robot", robot_, "--timeout", "3", "walk",
                     "--no-probe"});
  ASSERT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kWalking; },
                         seconds(5)))
      << walk.Peek().out << walk.Peek().err;
  Flood flood(domain_.id(), robot_, 64, 10000);
  ASSERT_TRUE(flood.Matched());
  std::this_thread::sleep_for(seconds(1));
  walk.Signal(SIGINT);  // the operator's Ctrl-C: its stop goes out under the flood
  const ChildResult ended = walk.Wait(seconds(10));
  EXPECT_EQ(ended.exit_code, 0) << ended.out << ended.err;
  EXPECT_TRUE(Contains(ended.out, "taken in rt cycle")) << ended.out;
  EXPECT_GE(State().stops_taken, 1u);
  EXPECT_TRUE(Eventually([this] { return State().mode == daemon::ControlMode::kBalancing; },
                         seconds(8)));
  EXPECT_FALSE(State().safety.damping);
}

class SurefootdOperatorSafetyTest : public SurefootdSafetyTest {
 protected:
  void SetUp() override {
    SurefootdSafetyTest::SetUp();
    StartDaemon();
    if (HasFatalFailure()) return;
    operator_.emplace(domain_.id(), robot_);
    ASSERT_TRUE(operator_->Connect());
  }

  // The replies to `commands`, written back to back (no wait between them).
  std::vector<surefoot_Reply> Burst(const std::vector<surefoot_Command>& commands) {
    for (const surefoot_Command& command : commands) operator_->commands.Write(command);
    std::vector<surefoot_Reply> replies;
    const auto deadline = std::chrono::steady_clock::now() + seconds(5);
    while (replies.size() < commands.size() && std::chrono::steady_clock::now() < deadline) {
      operator_->replies.TakeEach([&](const surefoot_Reply& reply, const dds_sample_info_t&) {
        if (reply.session == operator_->session) replies.push_back(reply);
      });
      std::this_thread::sleep_for(milliseconds(1));
    }
    return replies;
  }

  std::optional<dds::testing::TestOperator> operator_;
};

TEST_F(SurefootdOperatorSafetyTest, ABurstOfAcceptedCommandsIsCarriedOutInOrder) {
  StandUp();
  // Record every mode the rt loop passes through while the burst is carried out.
  std::atomic<bool> watching{true};
  std::vector<daemon::ControlMode> modes;
  std::thread watcher([&] {
    while (watching) {
      const daemon::ControlMode mode = State().mode;
      if (modes.empty() || modes.back() != mode) modes.push_back(mode);
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  const std::vector<surefoot_Reply> replies =
      Burst({operator_->Make(surefoot_CMD_DAMP), operator_->Make(surefoot_CMD_STAND)});
  std::this_thread::sleep_for(milliseconds(200));
  watching = false;
  watcher.join();
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0].kind, surefoot_CMD_DAMP);
  EXPECT_TRUE(replies[0].accepted) << replies[0].text;
  EXPECT_EQ(replies[1].kind, surefoot_CMD_STAND);
  EXPECT_TRUE(replies[1].accepted) << replies[1].text;
  EXPECT_LT(replies[0].command_id, replies[1].command_id);
  // The damp was carried out (the sit-down began), then the stand (standing up again).
  const auto sat = std::find(modes.begin(), modes.end(), daemon::ControlMode::kSittingDown);
  ASSERT_NE(sat, modes.end()) << "the damp never ran";
  EXPECT_NE(std::find(sat, modes.end(), daemon::ControlMode::kStandingUp), modes.end())
      << "the stand never ran after the damp";
}

TEST_F(SurefootdOperatorSafetyTest, AWalkRightAfterAnEStopInOneBurstIsRefused) {
  StandUp();
  surefoot_Command walk = operator_->Make(surefoot_CMD_WALK);
  walk.walk.probe = false;
  const std::vector<surefoot_Reply> replies =
      Burst({operator_->Make(surefoot_CMD_ESTOP), walk});
  ASSERT_EQ(replies.size(), 2u);
  const surefoot_Reply& estop = replies[0].kind == surefoot_CMD_ESTOP ? replies[0] : replies[1];
  const surefoot_Reply& walked = replies[0].kind == surefoot_CMD_WALK ? replies[0] : replies[1];
  EXPECT_TRUE(estop.accepted) << estop.text;
  EXPECT_FALSE(walked.accepted) << walked.text;
  EXPECT_EQ(walked.reason, surefoot_REASON_FAULT_LATCHED) << walked.text;
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(State().mode, daemon::ControlMode::kDamping);
  EXPECT_TRUE(State().safety.damping);
}

TEST_F(SurefootdSafetyTest, AWalkSpeedTheCrawlCannotWalkAtIsRefusedWithTheRange) {
  StartDaemon();
  StandUp();
  const ChildResult walk = Ctl({"walk", "--no-probe", "--speed", "0.03"});
  EXPECT_EQ(walk.exit_code, 1) << walk.out << walk.err;
  EXPECT_EQ(JsonField(walk.out, "reason"), "out-of-range") << walk.out;
  EXPECT_TRUE(Contains(JsonField(walk.out, "text"),
                       "walk.speed = 0.03 m/s is out of range: (0, 0.025] m/s"))
      << walk.out;
  // The probing walk paces itself: a speed of its own is refused, with why.
  const ChildResult probing = Ctl({"walk", "--speed", "0.01"});
  EXPECT_EQ(probing.exit_code, 1) << probing.out << probing.err;
  EXPECT_EQ(JsonField(probing.out, "reason"), "out-of-range") << probing.out;
  EXPECT_TRUE(Contains(JsonField(probing.out, "text"),
                       "walk.speed = 0.01 m/s is out of range for a probing walk: [0.025, 0.025]"))
      << probing.out;
  std::this_thread::sleep_for(milliseconds(300));
  EXPECT_EQ(State().mode, daemon::ControlMode::kBalancing);
}

TEST_F(SurefootdSafetyTest, AWalkToATargetWithoutAPositionEstimateIsRefused) {
  StartDaemon();  // damped: no estimate of the base position
  const ChildResult walk = Ctl({"walk", "--no-probe", "--target", "1e300,0"});
  EXPECT_EQ(walk.exit_code, 1) << walk.out << walk.err;
  EXPECT_EQ(JsonField(walk.out, "reason"), "unavailable") << walk.out;
  EXPECT_TRUE(Contains(JsonField(walk.out, "text"), "needs the base position estimate"))
      << walk.out;
}

TEST_F(SurefootdSafetyTest, SurefootctlWaitsForTheDaemonsReaderNotAnyReaderOfTheTopic) {
  // A third participant reads the command topic (a logger) before the daemon exists.
  dds::Participant logger(domain_.id());
  dds::Topic<surefoot_Command> topic(logger);
  dds::Reader<surefoot_Command> reader(logger, topic, dds::CommandReaderQos(robot_, seconds(1)));
  ChildProcess stand({kSurefootctl, "--json", "--robot", robot_, "--timeout", "20", "stand"});
  std::this_thread::sleep_for(seconds(2));  // long enough to match the logger
  StartDaemon();
  const ChildResult result = stand.Wait(seconds(25));
  EXPECT_EQ(result.exit_code, 0) << result.out << result.err;
  EXPECT_EQ(JsonField(result.out, "accepted"), "true") << result.out;
}

TEST_F(SurefootdSafetyTest, ASecondDaemonForTheSameRobotRefusesToStartNamingTheFirst) {
  StartDaemon();
  const std::string other_segment = segment_name_ + "-second";
  ChildProcess second(testing::SurefootdSimArgs(kSurefootd, robot_, other_segment));
  const ChildResult result = second.Wait(seconds(15));
  shm_unlink(other_segment.c_str());
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.err, "robot '" + robot_ + "' is already controlled by surefootd pid " +
                                       std::to_string(segment_->writer_pid())))
      << result.err;
  EXPECT_EQ(Ctl({"status"}).exit_code, 0) << "the first one stopped answering";
}

TEST_F(SurefootdSafetyTest, TheStateSegmentIsReadableByTheGroupOnly) {
  StartDaemon();
  struct stat info {};
  ASSERT_EQ(stat(("/dev/shm" + segment_name_).c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0640u);
  EXPECT_EQ(info.st_uid, geteuid());
}

TEST_F(SurefootdSafetyTest, TruncatingTheStateSegmentDoesNotKillTheDaemon) {
  StartDaemon();
  const int fd = open(("/dev/shm" + segment_name_).c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(ftruncate(fd, 0), 0);
  close(fd);
  std::this_thread::sleep_for(milliseconds(500));
  EXPECT_EQ(Ctl({"status"}).exit_code, 0) << daemon_->Peek().err;
  State();  // this process's reader survives it too (it reads zeros)
  EXPECT_TRUE(segment_->truncated());
  EXPECT_TRUE(Eventually([this] { return Contains(daemon_->Peek().err, "was truncated"); },
                         seconds(3)))
      << daemon_->Peek().err;
}

TEST_F(SurefootdSafetyTest, AKilledDaemonsSegmentIsStaleForTopAndTheNextDaemonReplacesIt) {
  StartDaemon();
  segment_.reset();
  daemon_->Signal(SIGKILL);
  daemon_->Wait(seconds(5));
  daemon_.reset();
  const ChildResult top =
      RunProgram({kSurefootctl, "top", "--segment", segment_name_, "--count", "1"}, seconds(10));
  EXPECT_EQ(top.exit_code, 3) << top.out << top.err;
  EXPECT_TRUE(Contains(top.err, "is stale")) << top.err;
  StartDaemon();  // the stale segment is replaced
  EXPECT_EQ(RunProgram({kSurefootctl, "top", "--segment", segment_name_, "--count", "1"},
                       seconds(10))
                .exit_code,
            0);
}

TEST_F(SurefootdSafetyTest, AStateSegmentOfAnotherUserIsAClearError) {
  const int fd = shm_open(segment_name_.c_str(), O_CREAT | O_EXCL | O_RDWR, 0644);
  ASSERT_GE(fd, 0);
  const bool chowned = fchown(fd, 65534, 65534) == 0;  // nobody
  close(fd);
  if (!chowned || geteuid() == 65534) GTEST_SKIP() << "cannot give the segment to another user";
  ChildProcess daemon(testing::SurefootdSimArgs(kSurefootd, robot_, segment_name_));
  const ChildResult result = daemon.Wait(seconds(15));
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_TRUE(Contains(result.err, "belongs to uid 65534")) << result.err;
}

}  // namespace
}  // namespace surefoot
