// surefootd --hal sim as a process: READY=1 on the test's own NOTIFY_SOCKET, the ODE robot stands up
// and the WBC holds it at the nominal stance (read from the shared-memory state segment), and SIGTERM sits it down,
// ends in damping and exits 0.

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "config/config_loader.h"
#include "daemon/daemon_config.h"
#include "daemon/shm_state.h"
#include "tests/testing/child_process.h"
#include "tests/daemon/notify_socket.h"

namespace surefoot::daemon {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// Largest |measured - pose| over the joints, rad (infinity if one is not finite).
double MaxDeviation(const DaemonState& state, const JointArray& pose) {
  double worst = 0.0;
  for (std::size_t j = 0; j < pose.size(); ++j) {
    const double d = std::abs(state.measured.joints[j].position - pose[j]);
    worst = std::isfinite(d) ? std::max(worst, d) : INFINITY;
  }
  return worst;
}

// Angle between the trunk's z axis and the vertical, rad, from the IMU's quaternion.
double Tilt(const DaemonState& state) {
  const auto& q = state.measured.imu.quaternion_WB;  // (w, x, y, z)
  const double zz = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
  return std::acos(std::clamp(zz, -1.0, 1.0));
}

template <typename Predicate>
bool Eventually(Predicate done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

TEST(SurefootdSimTest, StandsUpHoldsTheStanceAndSitsDownOnSigterm) {
  const config::RobotConfig robot = config::LoadRobotConfig("config/robot.yaml");
  const JointArray sit_pose = DaemonConfig{}.sit_pose;
  testing::NotifySocket notify;
  ASSERT_TRUE(notify.ok());
  const std::string segment = "/surefoot-test-sim-" + std::to_string(getpid());
  surefoot::testing::ChildProcess daemon(
      {SUREFOOTD, "--hal", "sim", "--scenario", "config/scenarios/flat.yaml", "--rt-priority", "0",
       "--rt-cpu", "-1", "--mpc-priority", "0", "--mpc-cpu", "-1", "--no-lock-memory",
       "--state-segment", segment, "--stand"},
      {}, "/tmp/surefootd_sim_test-" + std::to_string(getpid()) + ".log");
  ASSERT_GT(daemon.pid(), 0);

  bool ready = false;
  for (int i = 0; i < 60 && !ready; ++i) {
    const std::optional<std::string> message = notify.Receive(milliseconds(500));
    ready = message && message->find("READY=1") != std::string::npos;
    ASSERT_TRUE(daemon.running()) << daemon.Log();
  }
  ASSERT_TRUE(ready) << "no READY=1 within 30 s:\n" << daemon.Log();

  const ShmStateReader reader(segment);
  DaemonState state;
  reader.Read(&state);
  EXPECT_GT(MaxDeviation(state, robot.nominal_stance), 0.3) << "the robot starts crouched";
  ASSERT_TRUE(Eventually(
      [&] {
        reader.Read(&state);
        return state.mode == ControlMode::kBalancing;
      },
      seconds(30)))
      << "mode " << ToString(state.mode) << "\n" << daemon.Log();
  std::this_thread::sleep_for(seconds(1));  // holding
  reader.Read(&state);
  EXPECT_EQ(state.mode, ControlMode::kBalancing);
  EXPECT_FALSE(state.safety.damping) << DescribeFaults(state.safety.faults);
  // The WBC holds the trunk at the gait's height, a little lower than the joint-space stance.
  EXPECT_LT(MaxDeviation(state, robot.nominal_stance), 0.2);
  ASSERT_TRUE(state.estimate.valid);
  EXPECT_NEAR(state.estimate.p_WB[2],
              config::LoadControllerConfig("config/controller.yaml").gait.nominal_height_m, 0.02);
  EXPECT_LT(Tilt(state), 0.05);
  EXPECT_NEAR(state.measured.imu.accel_B[2], 9.81, 0.5);

  daemon.Signal(SIGTERM);
  bool saw_sitting = false;
  Eventually(
      [&] {
        reader.Read(&state);
        saw_sitting = saw_sitting || state.mode == ControlMode::kSittingDown;
        return !daemon.running();
      },
      seconds(30));
  EXPECT_EQ(daemon.WaitFor(seconds(5)), 0) << daemon.Log();
  EXPECT_TRUE(saw_sitting);
  // The segment stays mapped here after the daemon removed it: its last state is the last cycle's.
  reader.Read(&state);
  EXPECT_EQ(state.mode, ControlMode::kDamping);
  EXPECT_FALSE(state.safety.damping) << "a fault, not the sit-down: "
                                     << DescribeFaults(state.safety.faults);
  EXPECT_LT(MaxDeviation(state, sit_pose), MaxDeviation(state, robot.nominal_stance));
  EXPECT_NE(daemon.Log().find("surefootd: damping"), std::string::npos) << daemon.Log();
}

// A copy of config/ in a temporary folder with `from` replaced by `to` in `file` (which must
// hold it once); removed with the object.
class EditedConfig {
 public:
  EditedConfig(const std::string& file, const std::string& from, const std::string& to)
      : dir_(std::filesystem::temp_directory_path() /
             ("surefoot-config-" + std::to_string(getpid()) + "-" + std::to_string(++count_))) {
    std::filesystem::create_directories(dir_);
    for (const char* name : {"robot.yaml", "controller.yaml", "sim.yaml", "aliengo.urdf"}) {
      std::filesystem::copy_file(std::filesystem::path("config") / name, dir_ / name);
    }
    std::ifstream in(dir_ / file);
    std::stringstream text;
    text << in.rdbuf();
    std::string content = text.str();
    const std::size_t at = content.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    content.replace(at, from.size(), to);
    std::ofstream(dir_ / file, std::ios::trunc) << content;
  }
  ~EditedConfig() { std::filesystem::remove_all(dir_); }
  std::string dir() const { return dir_.string(); }

 private:
  static inline int count_ = 0;
  std::filesystem::path dir_;
};

// surefootd on `config`: its exit code within 20 s, and its log.
std::pair<int, std::string> RunOn(const EditedConfig& config) {
  const std::string log = "/tmp/surefootd-config-" + std::to_string(getpid()) + ".log";
  surefoot::testing::ChildProcess daemon(
      {SUREFOOTD, "--hal", "sim", "--config", config.dir(), "--robot",
       "config-" + std::to_string(getpid()), "--state-segment", "", "--rt-priority", "0",
       "--rt-cpu", "-1", "--mpc-priority", "0", "--mpc-cpu", "-1", "--no-lock-memory"},
      {}, log);
  std::optional<int> code = daemon.WaitFor(seconds(20));
  if (!code) {  // it runs: stop it
    daemon.Signal(SIGTERM);
    code = daemon.Wait(seconds(10)).exit_code;
  }
  return {*code, daemon.Log()};
}

// surefoot-sim refuses a physics step that does not divide the rt period; so must surefootd
// (it used to run on, and fault some cycles later).
TEST(SurefootdConfigTest, RefusesAPhysicsStepThatDoesNotDivideTheRtPeriod) {
  const EditedConfig config("sim.yaml", "time_step_s: 0.001", "time_step_s: 0.01");
  const auto [code, log] = RunOn(config);
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("sim.yaml: world.time_step_s = 0.01 s does not divide the controller "
                     "period 1 / loops.wbc_rate_hz = 0.004 s"),
            std::string::npos)
      << log;
}

// robot.yaml's limits are what the safety supervisor lets the joints reach: wider than the
// URDF's travel, they would let the controller drive a joint into its stop.
TEST(SurefootdConfigTest, RefusesRobotYamlLimitsWiderThanTheUrdfs) {
  const EditedConfig config("aliengo.urdf",
                            R"(<limit lower="-1.2217304763960306" upper="1.2217304763960306" effort="35.278" velocity="20"/>)",
                            R"(<limit lower="-0.5" upper="0.5" effort="35.278" velocity="20"/>)");
  const auto [code, log] = RunOn(config);
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("robot.yaml: joints[0] (FR_hip_joint): limits [-0.873, 0.873] rad are wider "
                     "than the URDF's"),
            std::string::npos)
      << log;
}

}  // namespace
}  // namespace surefoot::daemon
