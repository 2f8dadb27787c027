// Hardware in the loop over vcan0..vcan3: surefootd --hal can against surefoot-sim emulate (the ODE
// robot behind the MIT motor protocol). The daemon stands the emulated robot up and holds it; a bus
// that goes silent makes it damp and report the fault; garbage frames on a bus are counted and
// ignored; SIGTERM sits the robot down. Timeouts are generous (the VM is several times slower than
// this machine and has one CPU); nothing here asserts timing.
//
// In the TCG VM the emulator's physics runs at 0.1..0.4 x real time (ODE's floating point is
// emulated): the daemon's stand-up, timed on the wall clock, would reach the robot several times
// faster than configured, too fast to stand up from the belly. The rig's daemon therefore stands up
// over kStandUpSeconds and sits down over kSitDownSeconds of wall time, a few seconds of simulated
// time even there; the outcome is judged on the emulator's ground truth (its status lines).

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "daemon/daemon_config.h"
#include "daemon/shm_state.h"
#include "hal/can/can_frame.h"
#include "hal/can/socket_can.h"
#include "model/algorithms.h"
#include "model/robot_model.h"
#include "tests/testing/child_process.h"
#include "tests/daemon/notify_socket.h"
#include "tests/hal_can/vcan.h"

namespace surefoot::daemon {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::seconds;
using surefoot::testing::ChildProcess;

const std::vector<std::string> kBuses{"vcan0", "vcan1", "vcan2", "vcan3"};
constexpr double kStandUpSeconds = 30.0;
constexpr const char* kSitDownSeconds = "20";

#define NEED_ALL_VCAN()                                 \
  do {                                                  \
    for (const std::string& bus : kBuses) SUREFOOT_NEED_VCAN(bus); \
  } while (0)

template <typename Predicate>
bool Eventually(Predicate done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(milliseconds(10));
  }
  return true;
}

double MaxDeviation(const DaemonState& state, const JointArray& pose) {
  double worst = 0.0;
  for (std::size_t j = 0; j < pose.size(); ++j) {
    const double d = std::abs(state.measured.joints[j].position - pose[j]);
    worst = std::isfinite(d) ? std::max(worst, d) : INFINITY;
  }
  return worst;
}

// A config folder whose robot.yaml puts the four buses on vcan0..vcan3.
fs::path MakeConfig() {
  const fs::path dir = fs::temp_directory_path() / ("surefoot-hil-" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const char* file : {"aliengo.urdf", "sim.yaml"}) {
    fs::copy_file(fs::path("config") / file, dir / file, fs::copy_options::overwrite_existing);
  }
  const auto read = [](const char* path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  const std::string controller = read("config/controller.yaml");
  const std::string slow = std::regex_replace(
      controller, std::regex("(stand_up:\\s*\\n\\s*duration_s:) [0-9.]+"),
      "$1 " + std::to_string(kStandUpSeconds));
  if (slow == controller) throw std::runtime_error("config/controller.yaml: no stand_up.duration_s");
  std::ofstream(dir / "controller.yaml") << slow;
  std::string yaml = std::regex_replace(read("config/robot.yaml"), std::regex("interface: can([0-3])"),
                                        "interface: vcan$1");
  // The VM shares one slow CPU (itself shared with a loaded host) between the daemon, the
  // emulator's bus thread and its physics: replies and IMU samples may come many cycles late
  // there without the bus being gone (100 cycles = 0.4 s at 250 Hz).
  yaml = std::regex_replace(yaml, std::regex("max_missed_replies: [0-9]+"),
                            "max_missed_replies: 100");
  std::ofstream(dir / "robot.yaml") << yaml;
  return dir;
}

// The emulator's last status line: its ground truth of the trunk.
struct Truth {
  double sim_s = NAN;
  double height_m = NAN;
  double tilt_deg = NAN;
};

std::optional<Truth> LastTruth(const std::string& log) {
  static const std::regex kStatus(
      "status: sim ([-0-9.e+]+) s, real-time factor [-0-9.e+a-z]+, behind [-0-9.e+]+ s, "
      "trunk at ([-0-9.e+]+) m, tilt ([-0-9.e+a-z]+) deg");
  std::optional<Truth> last;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), kStatus); it != std::sregex_iterator();
       ++it) {
    last = Truth{std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3])};
  }
  return last;
}

// The emulator and the daemon on the vcan buses; the robot standing once Start returned true.
class HilRig {
 public:
  explicit HilRig(const std::vector<std::string>& emulator_flags)
      : config_(MakeConfig()),
        segment_("/surefoot-test-hil-" + std::to_string(getpid())) {
    std::vector<std::string> args{SUREFOOT_SIM, "emulate", "--can", "vcan0,vcan1,vcan2,vcan3",
                                  "--config", config_.string()};
    args.insert(args.end(), emulator_flags.begin(), emulator_flags.end());
    emulator_.emplace(args, std::map<std::string, std::string>{}, log_base() + "-emulator.log");
  }
  ~HilRig() {
    daemon_.reset();
    if (emulator_) emulator_->Signal(SIGTERM);
    if (emulator_) emulator_->WaitFor(seconds(10));
    fs::remove_all(config_);
  }

  // Starts the daemon once the emulator is ready; waits for READY=1 and the stance.
  ::testing::AssertionResult Start() {
    if (!Eventually([&] { return emulator_->Log().find("emulate: ready") != std::string::npos ||
                                 !emulator_->running(); },
                    seconds(60)) ||
        !emulator_->running()) {
      return ::testing::AssertionFailure() << "emulator not ready:\n" << emulator_->Log();
    }
    daemon_.emplace(std::vector<std::string>{SUREFOOTD, "--hal", "can", "--config", config_.string(),
                                             "--rt-priority", "0", "--rt-cpu", "-1",
                                             "--mpc-priority", "0", "--mpc-cpu", "-1",
                                             "--no-lock-memory", "--state-segment", segment_,
                                             "--sit-down-s", kSitDownSeconds,
                                             // The joint-space hold: in the VM the emulated
                                             // physics runs at a fraction of real time and the
                                             // rt loop misses most of its deadlines; the WBC's
                                             // stand is tested natively (tests/dds, daemon).
                                             "--no-balance", "--stand"},
                    std::map<std::string, std::string>{}, log_base() + "-surefootd.log");
    bool ready = false;
    for (int i = 0; i < 120 && !ready && daemon_->running(); ++i) {
      const std::optional<std::string> message = notify_.Receive(milliseconds(500));
      ready = message && message->find("READY=1") != std::string::npos;
    }
    if (!ready) return ::testing::AssertionFailure() << "no READY=1:\n" << Logs();
    reader_.emplace(segment_);
    DaemonState state;
    if (!Eventually([&] {
          reader_->Read(&state);
          return state.mode == ControlMode::kStanding || state.safety.damping;
        },
                    seconds(30 + static_cast<int>(kStandUpSeconds))) ||
        state.mode != ControlMode::kStanding) {
      return ::testing::AssertionFailure()
             << "not standing: " << ToString(state.mode) << ", faults "
             << DescribeFaults(state.safety.faults) << "\n" << Logs();
    }
    return ::testing::AssertionSuccess();
  }

  DaemonState State() const {
    DaemonState state;
    reader_->Read(&state);
    return state;
  }
  // A status line of the emulator written after this call (the ground truth of now).
  std::optional<Truth> FreshTruth() {
    const std::optional<Truth> before = LastTruth(emulator_->Log());
    std::optional<Truth> now;
    Eventually(
        [&] {
          now = LastTruth(emulator_->Log());
          return now && (!before || now->sim_s > before->sim_s);
        },
        seconds(20));
    return now && (!before || now->sim_s > before->sim_s) ? now : std::nullopt;
  }
  ChildProcess& daemon() { return *daemon_; }
  ChildProcess& emulator() { return *emulator_; }
  std::string Logs() const {
    return "--- surefootd:\n" + (daemon_ ? daemon_->Log() : std::string()) +
           "--- emulator:\n" + emulator_->Log();
  }
  // SIGTERM to the daemon; true if it exited 0 within a minute. `saw_sitting`: the sit-down ran.
  bool Stop(bool* saw_sitting) {
    daemon_->Signal(SIGTERM);
    *saw_sitting = false;
    Eventually(
        [&] {
          *saw_sitting = *saw_sitting || State().mode == ControlMode::kSittingDown;
          return !daemon_->running();
        },
        seconds(60 + std::stoi(kSitDownSeconds)));
    return daemon_->WaitFor(seconds(1)) == std::optional<int>(0);
  }

 private:
  static std::string log_base() {
    return (fs::temp_directory_path() / ("surefoot-hil-" + std::to_string(getpid()))).string();
  }

  fs::path config_;
  std::string segment_;
  testing::NotifySocket notify_;
  std::optional<ChildProcess> emulator_;
  std::optional<ChildProcess> daemon_;
  std::optional<ShmStateReader> reader_;
};

TEST(SurefootdHilTest, StandsTheEmulatedRobotUpHoldsItAndSitsDownOnSigterm) {
  NEED_ALL_VCAN();
  HilRig rig({});
  ASSERT_TRUE(rig.Start());
  const config::RobotConfig robot = config::LoadRobotConfig("config/robot.yaml");
  const model::RobotModel model = model::RobotModel::LoadFromFile(robot.urdf);
  const double stand_height =
      model::CalcStandingHeight(model, model::Vector12(robot.nominal_stance.data()));

  // Stands: the joints at the stance, the trunk upright at the stand height (ground truth).
  std::optional<Truth> truth = rig.FreshTruth();
  ASSERT_TRUE(truth) << rig.Logs();
  EXPECT_LT(truth->tilt_deg, 5.0) << rig.Logs();
  EXPECT_NEAR(truth->height_m, stand_height, 0.03) << rig.Logs();
  DaemonState state = rig.State();
  EXPECT_EQ(state.mode, ControlMode::kStanding) << rig.Logs();
  EXPECT_LT(MaxDeviation(state, robot.nominal_stance), 0.1) << rig.Logs();
  EXPECT_TRUE(state.measured.imu.valid);
  EXPECT_NEAR(state.measured.imu.accel_B[2], 9.81, 1.0);

  // Holds: a few seconds later (at least one of simulated time) nothing has changed.
  const double stood_at = truth->sim_s;
  ASSERT_TRUE(Eventually(
      [&] {
        truth = rig.FreshTruth();
        return !truth || truth->sim_s > stood_at + 1.0;
      },
      seconds(60)));
  ASSERT_TRUE(truth) << rig.Logs();
  EXPECT_LT(truth->tilt_deg, 5.0) << rig.Logs();
  EXPECT_NEAR(truth->height_m, stand_height, 0.03) << rig.Logs();
  state = rig.State();
  EXPECT_EQ(state.mode, ControlMode::kStanding) << rig.Logs();
  EXPECT_FALSE(state.safety.damping) << DescribeFaults(state.safety.faults);
  EXPECT_LT(MaxDeviation(state, robot.nominal_stance), 0.1) << rig.Logs();

  // SIGTERM: the sit-down, then damping; the daemon exits 0; the robot is down, upright.
  bool saw_sitting = false;
  EXPECT_TRUE(rig.Stop(&saw_sitting)) << rig.Logs();
  EXPECT_TRUE(saw_sitting);
  state = rig.State();  // the last cycle's state: the segment stays mapped here
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_FALSE(state.safety.damping) << DescribeFaults(state.safety.faults);
  EXPECT_LT(MaxDeviation(state, DaemonConfig{}.sit_pose),
            MaxDeviation(state, robot.nominal_stance));
  truth = rig.FreshTruth();
  ASSERT_TRUE(truth) << rig.Logs();
  EXPECT_LT(truth->height_m, stand_height - 0.1) << rig.Logs();
  EXPECT_LT(truth->tilt_deg, 10.0) << rig.Logs();
}

TEST(SurefootdHilTest, ASilentBusMakesTheDaemonDampAndReportTheFault) {
  NEED_ALL_VCAN();
  HilRig rig({"--silent-bus", "2", "--silent-on-signal"});
  ASSERT_TRUE(rig.Start());
  rig.emulator().Signal(SIGUSR1);  // bus 2 (vcan2, the RR leg: joints 6..8) goes silent
  DaemonState state;
  ASSERT_TRUE(Eventually(
      [&] {
        state = rig.State();
        return state.safety.damping;
      },
      seconds(30)))
      << rig.Logs();
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_NE(state.safety.faults & (FaultBit(Fault::kJointNotReporting) | FaultBit(Fault::kReadError)),
            0u)
      << DescribeFaults(state.safety.faults);
  if (state.safety.reason == Fault::kJointNotReporting) {
    EXPECT_GE(state.safety.reason_joint, 6);
    EXPECT_LE(state.safety.reason_joint, 8);
  }
  EXPECT_TRUE(Eventually([&] { return rig.daemon().Log().find("(fault: ") != std::string::npos; },
                         seconds(10)))
      << rig.Logs();
  bool saw_sitting = false;
  EXPECT_TRUE(rig.Stop(&saw_sitting)) << rig.Logs();
  EXPECT_FALSE(saw_sitting) << "a latched fault damps; it does not sit down";
}

TEST(SurefootdHilTest, GarbageFramesAreCountedAndIgnored) {
  NEED_ALL_VCAN();
  HilRig rig({});
  ASSERT_TRUE(rig.Start());
  // Frames no motor or IMU sends: a short frame on the host id, unknown ids, extended and remote
  // frames. The emulator ignores them too (no motor has these ids).
  hal::can::CanSocket socket("vcan1");
  constexpr int kRounds = 100;
  std::vector<hal::can::CanFrame> garbage;
  for (int i = 0; i < kRounds; ++i) {
    garbage.push_back(hal::can::CanFrame{0x000, 3, false, false, {1, 2, 3}});
    garbage.push_back(hal::can::CanFrame{0x7F0, 8, false, false, {0xFF, 0, 0, 0, 0, 0, 0, 0xAA}});
    garbage.push_back(hal::can::CanFrame{0x1ABCDE, 8, true, false, {}});
  }
  int sent = 0;
  for (std::size_t i = 0; i < garbage.size(); i += 30) {
    const std::size_t n = std::min<std::size_t>(30, garbage.size() - i);
    sent += static_cast<int>(
        socket.Send(std::span<const hal::can::CanFrame>(garbage.data() + i, n)).count);
    std::this_thread::sleep_for(milliseconds(20));
  }
  ASSERT_EQ(sent, 3 * kRounds);
  std::this_thread::sleep_for(seconds(1));
  const DaemonState state = rig.State();
  EXPECT_EQ(state.mode, ControlMode::kStanding) << rig.Logs();
  EXPECT_FALSE(state.safety.damping) << DescribeFaults(state.safety.faults);

  bool saw_sitting = false;
  ASSERT_TRUE(rig.Stop(&saw_sitting)) << rig.Logs();
  std::smatch match;
  const std::string log = rig.daemon().Log();
  ASSERT_TRUE(std::regex_search(log, match, std::regex("bus vcan1: .*garbage ([0-9]+)"))) << log;
  EXPECT_EQ(std::stoi(match[1]), sent) << log;
  ASSERT_TRUE(std::regex_search(log, match, std::regex("bus vcan0: .*garbage ([0-9]+)"))) << log;
  EXPECT_EQ(std::stoi(match[1]), 0) << log;
}

}  // namespace
}  // namespace surefoot::daemon
