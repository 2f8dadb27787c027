#include "config/config_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace surefoot::config {
namespace {

const std::filesystem::path kConfigDir = std::filesystem::path(SUREFOOT_SOURCE_DIR) / "config";

template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// 1-based line of the first occurrence of `needle` in `text`.
int LineOf(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

// The shipped files copied into a fresh temporary folder (with a stand-in aliengo.urdf, which
// the loader only checks for existence), where each test writes its bad variant.
class ConfigLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string dir_name = ("surefoot_config_loader_test_" + std::to_string(::getpid()) + "_" +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::replace(dir_name.begin(), dir_name.end(), '/', '_');
    dir_ = std::filesystem::temp_directory_path() / dir_name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "aliengo.urdf") << "<robot name=\"stand-in\"/>\n";
    robot_text_ = ReadText(kConfigDir / "robot.yaml");
    controller_text_ = ReadText(kConfigDir / "controller.yaml");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // The shipped text with `from` (which must occur exactly once) replaced by `to`.
  static std::string Replace(const std::string& text, const std::string& from,
                             const std::string& to) {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "not unique: " << from;
    if (pos == std::string::npos) return text;
    return text.substr(0, pos) + to + text.substr(pos + from.size());
  }

  std::filesystem::path Write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }

  // The ConfigError message of loading `text` as robot.yaml ("" if it loads).
  std::string RobotError(const std::string& text) {
    const auto path = Write("robot.yaml", text);
    return ErrorOf([&] { LoadRobotConfig(path); });
  }
  std::string ControllerError(const std::string& text) {
    const auto path = Write("controller.yaml", text);
    return ErrorOf([&] { LoadControllerConfig(path); });
  }
  std::string RobotPrefix(int line) {
    return (dir_ / "robot.yaml").string() + ":" + std::to_string(line) + ": ";
  }
  std::string ControllerPrefix(int line) {
    return (dir_ / "controller.yaml").string() + ":" + std::to_string(line) + ": ";
  }

  std::filesystem::path dir_;
  std::string robot_text_;
  std::string controller_text_;
};

// ---- the shipped files ----

TEST_F(ConfigLoaderTest, ShippedControllerHoldsThePapersValues) {
  const ControllerConfig c = LoadControllerConfig(kConfigDir / "controller.yaml");
  EXPECT_EQ(c.loops.wbc_rate_hz, 250.0);
  EXPECT_EQ(c.loops.mpc_rate_hz, 100.0);
  EXPECT_EQ(c.mpc.horizon_s, 1.0);
  EXPECT_EQ(c.mpc.dt_s, 0.015);
  EXPECT_EQ(c.gait.stride_duration_s, 4.0);
  EXPECT_EQ(c.gait.target_distance_m, 0.10);
  EXPECT_EQ(c.mpc.friction_coefficient, 0.5);
  EXPECT_EQ(c.probing.envelope_hold_s, 0.1);
  EXPECT_EQ(c.probing.alternative_footholds, 3);
  EXPECT_EQ(c.probing.alternative_spacing_m, 0.075);
  EXPECT_EQ(c.probing.probe_around_points, 4);
  EXPECT_EQ(c.probing.probe_around_radius_m, 0.025);
  EXPECT_EQ(c.probing.collapse_displacement_m, 0.03);
  EXPECT_EQ(c.estimation.contact_samples, 3);
}

TEST_F(ConfigLoaderTest, ShippedControllerHoldsTableOne) {
  const MpcConfig m = LoadControllerConfig(kConfigDir / "controller.yaml").mpc;
  const std::vector<std::pair<BarrierParams, BarrierParams>> pairs = {
      {m.friction_cone, {10.0, 0.1}},         {m.foot_placement, {0.1, 0.005}},
      {m.joint_position_limits, {0.1, 0.01}}, {m.joint_velocity_limits, {0.1, 0.1}},
      {m.contact_force_limits, {1.0, 0.5}},   {m.support_polygon, {100.0, 0.02}},
      {m.probing_force, {0.7, 0.7}}};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].first.mu, pairs[i].second.mu) << "row " << i;
    EXPECT_EQ(pairs[i].first.delta, pairs[i].second.delta) << "row " << i;
  }
}

TEST_F(ConfigLoaderTest, ShippedRobotHoldsTheAliengoLayout) {
  const RobotConfig r = LoadRobotConfig(Write("robot.yaml", robot_text_));
  EXPECT_EQ(r.urdf, dir_ / "aliengo.urdf");
  ASSERT_EQ(r.buses.size(), 4u);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_EQ(r.buses[leg].interface, "can" + std::to_string(leg));
    EXPECT_EQ(r.buses[leg].bitrate, 1000000);
    EXPECT_EQ(r.buses[leg].host_id, 0);
    for (int j = 0; j < 3; ++j) {
      const JointConfig& joint = r.joints[3 * leg + j];
      EXPECT_EQ(joint.name, kJointNames[3 * leg + j]);
      EXPECT_EQ(joint.bus, leg);
      EXPECT_EQ(joint.motor_id, j + 1);
    }
    EXPECT_EQ(r.nominal_stance[3 * leg + 1], 0.67);
    EXPECT_EQ(r.nominal_stance[3 * leg + 2], -1.3);
  }
  EXPECT_EQ(r.joints[1].lower, -0.524);
  EXPECT_EQ(r.joints[1].upper, 3.927);
  EXPECT_EQ(r.joints[2].lower, -2.775);
  EXPECT_EQ(r.joints[2].torque_limit, 44.4);
  EXPECT_EQ(r.joints[2].velocity_limit, 15.89);
  EXPECT_EQ(r.joints[0].torque_limit, 35.278);
  EXPECT_EQ(r.imu.base_id, 0x100);
  EXPECT_EQ(r.reply_timeout, std::chrono::milliseconds(2));
}

TEST_F(ConfigLoaderTest, ShippedRobotPointsAtTheProjectsUrdf) {
  if (!std::filesystem::exists(kConfigDir / "aliengo.urdf")) {
    GTEST_SKIP() << "config/aliengo.urdf is not in this tree yet";
  }
  EXPECT_EQ(LoadRobotConfig(kConfigDir / "robot.yaml").urdf,
            std::filesystem::absolute(kConfigDir / "aliengo.urdf").lexically_normal());
}

TEST_F(ConfigLoaderTest, ShippedFilesAreCompatible) {
  const RobotConfig r = LoadRobotConfig(Write("robot.yaml", robot_text_));
  const ControllerConfig c = LoadControllerConfig(kConfigDir / "controller.yaml");
  EXPECT_NO_THROW(CheckConfigsCompatible(r, c));
}

TEST(MpcIntervalTest, HorizonThatDtDoesNotDivideGetsAShorterLastInterval) {
  EXPECT_EQ(CalcMpcIntervalCount({.horizon_s = 1.0, .dt_s = 0.015}), 67);
  // 0.9 / 0.015 is 59.999999999999993 in doubles: still 60 intervals, not 61 or 59.
  EXPECT_EQ(CalcMpcIntervalCount({.horizon_s = 0.9, .dt_s = 0.015}), 60);
}

// ---- each kind of bad input: the message names file, line, key path, value and range ----

TEST_F(ConfigLoaderTest, UnknownTopLevelKeyIsRefused) {
  const std::string text = controller_text_ + "extra_section: 1\n";
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "extra_section")) +
                "extra_section: unknown key: got extra_section, allowed one of {loops, gait, mpc, "
                "probing, estimation, wbc, balance, stand_up, terrain}");
}

TEST_F(ConfigLoaderTest, UnknownNestedKeyIsRefused) {
  const std::string text = Replace(controller_text_, "friction_cone: {mu: 10.0, delta: 0.1}",
                                   "friction_cone: {mu: 10.0, delta: 0.1, muu: 3}");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "muu")) +
                "mpc.friction_cone.muu: unknown key: got muu, allowed one of {mu, delta}");
}

TEST_F(ConfigLoaderTest, MissingRequiredKeyIsRefused) {
  const std::string text = Replace(controller_text_, "  dt_s: 0.015", "  # dt_s: 0.015");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "mpc:")) +
                "mpc.dt_s: missing required key: got nothing, allowed a number in (0, 0.1]");
}

TEST_F(ConfigLoaderTest, StringForNumberIsRefused) {
  const std::string text = Replace(controller_text_, "horizon_s: 1.0", "horizon_s: one");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "horizon_s")) +
                "mpc.horizon_s: wrong type: got one, allowed a number in (0, 10]");
}

TEST_F(ConfigLoaderTest, ListForMapIsRefused) {
  const std::string text = Replace(robot_text_, "imu:\n  bus: 0", "imu: [0]\nold_imu:\n  bus: 0");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "imu: [0]")) +
                                  "imu: wrong type: got a list of 1, allowed a map");
}

TEST_F(ConfigLoaderTest, OutOfRangeIsRefused) {
  const std::string text =
      Replace(controller_text_, "friction_coefficient: 0.5   #", "friction_coefficient: 2.5   #");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "friction_coefficient: 2.5")) +
                "mpc.friction_coefficient: out of range: got 2.5, allowed (0, 2]");
}

// The SQP's thread count: 1 as shipped, an integer in [1, 16].
TEST_F(ConfigLoaderTest, SqpThreadsOutOfRangeIsRefused) {
  EXPECT_EQ(LoadControllerConfig(kConfigDir / "controller.yaml").mpc.sqp_threads, 1);
  for (const std::string bad : {"0", "17"}) {
    const std::string text =
        Replace(controller_text_, "sqp_threads: 1 ", "sqp_threads: " + bad + " ");
    EXPECT_EQ(ControllerError(text),
              ControllerPrefix(LineOf(text, "sqp_threads: " + bad)) +
                  "mpc.sqp_threads: out of range: got " + bad + ", allowed [1, 16]");
  }
}

TEST_F(ConfigLoaderTest, NanIsRefused) {
  const std::string text = Replace(controller_text_, "mu: 100.0", "mu: .nan");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, ".nan")) +
                "mpc.support_polygon.mu: not finite: got .nan, allowed a number in (0, 10000]");
}

TEST_F(ConfigLoaderTest, ZeroBarrierDeltaIsRefused) {
  const std::string text = Replace(controller_text_, "delta: 0.005", "delta: 0");
  EXPECT_EQ(ControllerError(text), ControllerPrefix(LineOf(text, "delta: 0}")) +
                                       "mpc.foot_placement.delta: out of range: got 0, allowed "
                                       "(0, 1000]");
}

TEST_F(ConfigLoaderTest, DuplicateMotorIdOnABusIsRefused) {
  const std::string from = "bus: 1, motor_id: 2";
  const std::string text = Replace(robot_text_, from, "bus: 1, motor_id: 1");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "FL_thigh_joint")) +
                                  "joints[4].motor_id: duplicate motor id on bus 1 (can1): got "
                                  "1, allowed an id not used by joints[3] (FL_hip_joint)");
}

TEST_F(ConfigLoaderTest, MotorIdEqualToHostIdIsRefused) {
  const std::string text = Replace(robot_text_, "{interface: can2, bitrate: 1000000, host_id: 0}",
                                   "{interface: can2, bitrate: 1000000, host_id: 3}");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "RR_calf_joint")) +
                                  "joints[8].motor_id: equals the host id of bus 2 (can2): got 3, "
                                  "allowed an id in [1, 2047] other than 3");
}

TEST_F(ConfigLoaderTest, BadDirectionIsRefused) {
  const std::string text = Replace(robot_text_, "bus: 1, motor_id: 2, direction: 1,",
                                   "bus: 1, motor_id: 2, direction: 0,");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "FL_thigh_joint")) +
                                  "joints[4].direction: not a sense: got 0, allowed +1 or -1");
}

TEST_F(ConfigLoaderTest, LowerNotBelowUpperIsRefused) {
  const std::string text = Replace(robot_text_, "RL_hip_joint,   lower: -0.873, upper: 0.873",
                                   "RL_hip_joint,   lower: 0.9, upper: 0.873");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "RL_hip_joint")) +
                                  "joints[9].upper: not above lower: got 0.873, allowed > 0.9");
}

TEST_F(ConfigLoaderTest, JointOutOfSurefootOrderIsRefused) {
  std::string text = Replace(robot_text_, "name: FL_hip_joint,", "name: FR_hip_joint,");
  EXPECT_EQ(RobotError(text),
            RobotPrefix(LineOf(text, "bus: 1, motor_id: 1")) +
                "joints[3].name: not the joint of this position in Surefoot order: got "
                "FR_hip_joint, allowed FL_hip_joint (order FR, FL, RR, RL x hip, thigh, calf)");
}

TEST_F(ConfigLoaderTest, BusIndexOutOfRangeIsRefused) {
  const std::string text = Replace(robot_text_, "bus: 3, motor_id: 3", "bus: 4, motor_id: 3");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "RL_calf_joint")) +
                                  "joints[11].bus: out of range: got 4, allowed [0, 3]");
}

TEST_F(ConfigLoaderTest, MotorModelIndexOutOfRangeIsRefused) {
  const std::string text = Replace(robot_text_,
                                   "motor_id: 3, direction: 1,  zero_offset: 0.0, "
                                   "motor_model: 1}\n  - {name: RR",
                                   "motor_id: 3, direction: 1,  zero_offset: 0.0, "
                                   "motor_model: 2}\n  - {name: RR");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "FL_calf_joint")) +
                                  "joints[5].motor_model: out of range: got 2, allowed [0, 1]");
}

TEST_F(ConfigLoaderTest, TorqueLimitBeyondMotorModelIsRefused) {
  const std::string text = Replace(robot_text_, "    t_min: -50.0\n    t_max: 50.0",
                                   "    t_min: -40.0\n    t_max: 40.0");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "FR_calf_joint")) +
                                  "joints[2].torque_limit: outside the torque range of motor model "
                                  "'aliengo_calf': got 44.4, allowed <= 40");
}

TEST_F(ConfigLoaderTest, LimitOutsideMotorPositionRangeIsRefused) {
  // p range +-3 with direction -1 and zero_offset -1 covers joint angles [-4, 2].
  std::string text = Replace(robot_text_,
                             "    p_min: -12.5\n    p_max: 12.5\n    v_min: -30.0\n"
                             "    v_max: 30.0\n    kp_min: 0.0\n    kp_max: 500.0\n"
                             "    kd_min: 0.0\n    kd_max: 5.0\n    t_min: -40.0",
                             "    p_min: -3.0\n    p_max: 3.0\n    v_min: -30.0\n"
                             "    v_max: 30.0\n    kp_min: 0.0\n    kp_max: 500.0\n"
                             "    kd_min: 0.0\n    kd_max: 5.0\n    t_min: -40.0");
  text = Replace(text, "bus: 0, motor_id: 2, direction: -1, zero_offset: 0.0",
                 "bus: 0, motor_id: 2, direction: -1, zero_offset: -1.0");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "FR_thigh_joint")) +
                                  "joints[1].upper: outside the position range of motor model "
                                  "'aliengo_hip_thigh': got 3.927, allowed [-4, 2] (after "
                                  "gear_ratio, direction and zero_offset)");
}

TEST_F(ConfigLoaderTest, NominalStanceOutsideJointLimitsIsRefused) {
  const std::string text = Replace(robot_text_, "nominal_stance:\n  - [0.0, 0.67, -1.3]",
                                   "nominal_stance:\n  - [0.0, 0.67, -0.3]");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "nominal_stance:")) +
                                  "nominal_stance[0][2]: outside the limits of FR_calf_joint: got "
                                  "-0.3, allowed [-2.775, -0.646]");
}

TEST_F(ConfigLoaderTest, ImuIdUsedByAMotorIsRefused) {
  const std::string text = Replace(robot_text_, "base_id: 0x100", "base_id: 2    ");
  EXPECT_EQ(RobotError(text), RobotPrefix(LineOf(text, "base_id: 2")) +
                                  "imu.base_id: used by joints[1] (FR_thigh_joint) on the same "
                                  "bus: got 2, allowed an id no motor or host on the bus uses");
}

TEST_F(ConfigLoaderTest, MissingUrdfIsRefusedWithItsResolvedPath) {
  std::filesystem::remove(dir_ / "aliengo.urdf");
  EXPECT_EQ(RobotError(robot_text_),
            RobotPrefix(LineOf(robot_text_, "urdf: aliengo.urdf")) + "urdf: file not found: got " +
                (dir_ / "aliengo.urdf").string() +
                ", allowed an existing URDF file (a relative path starts at the YAML file's "
                "folder)");
}

TEST_F(ConfigLoaderTest, MpcFasterThanWbcIsRefused) {
  const std::string text = Replace(controller_text_, "mpc_rate_hz: 100.0", "mpc_rate_hz: 300.0");
  EXPECT_EQ(
      ControllerError(text),
      ControllerPrefix(LineOf(text, "mpc_rate_hz")) +
          "loops.mpc_rate_hz: faster than the WBC loop: got 300, allowed <= wbc_rate_hz = 250");
}

TEST_F(ConfigLoaderTest, DtLongerThanHorizonIsRefused) {
  const std::string text = Replace(controller_text_, "horizon_s: 1.0", "horizon_s: 0.01");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "dt_s:")) +
                "mpc.dt_s: longer than the horizon: got 0.015, allowed <= horizon_s = 0.01");
}

TEST_F(ConfigLoaderTest, TooManyMpcIntervalsAreRefused) {
  std::string text = Replace(controller_text_, "horizon_s: 1.0", "horizon_s: 10.0");
  text = Replace(text, "dt_s: 0.015", "dt_s: 0.005");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "dt_s:")) +
                "mpc.dt_s: too many intervals over the horizon: got 0.005 (2000 intervals), "
                "allowed >= horizon_s / 1000");
}

TEST_F(ConfigLoaderTest, EnvelopeHoldShorterThanMpcPeriodIsRefused) {
  const std::string text =
      Replace(controller_text_, "envelope_hold_s: 0.1", "envelope_hold_s: 0.005");
  EXPECT_EQ(ControllerError(text), ControllerPrefix(LineOf(text, "envelope_hold_s")) +
                                       "probing.envelope_hold_s: shorter than one MPC period: got "
                                       "0.005, allowed >= 1 / loops.mpc_rate_hz = 0.01");
}

// Pressing with the CoM nearer the polygon's edge than the MPC's own constraint allows could
// never be reached: refused, naming both keys.
TEST_F(ConfigLoaderTest, ProbeSupportMarginInsideTheMpcMarginIsRefused) {
  const std::string text = Replace(controller_text_, "probe_support_margin_m: 0.03",
                                   "probe_support_margin_m: 0.01");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "probe_support_margin_m: 0.01")) +
                "probing.probe_support_margin_m: inside the support polygon constraint's margin: "
                "got 0.01, allowed >= mpc.support_polygon_margin_m = 0.02");
}

TEST_F(ConfigLoaderTest, WbcForceBoundsInTheWrongOrderAreRefused) {
  const std::string text =
      Replace(controller_text_, "min_normal_force_n: 5.0", "min_normal_force_n: 500.0");
  EXPECT_EQ(ControllerError(text), ControllerPrefix(LineOf(text, "# upper bound of f_n")) +
                                       "wbc.max_normal_force_n: not above min_normal_force_n: got "
                                       "400, allowed > 500");
}

// ---- the WBC, balance-mode and estimator figures (formerly C++ defaults) ----

TEST_F(ConfigLoaderTest, ShippedControllerHoldsTheWbcFigures) {
  const WbcConfig w = LoadControllerConfig(kConfigDir / "controller.yaml").wbc;
  EXPECT_EQ(w.wrench_weights, (std::array<double, 6>{1.0, 1.0, 1.0, 10.0, 10.0, 10.0}));
  EXPECT_TRUE(w.compensate_disturbance);
  EXPECT_EQ(w.max_compensated_force_n, 150.0);
  EXPECT_EQ(w.max_compensated_torque_nm, 40.0);
  EXPECT_EQ(w.torque_limit_fraction, 1.0);
  EXPECT_EQ(w.stance_release_speed_mps, 1.0);
  EXPECT_EQ(w.force_bias_weight, 0.001);
}

TEST_F(ConfigLoaderTest, ShippedControllerHoldsTheBalanceFigures) {
  const ControllerConfig c = LoadControllerConfig(kConfigDir / "controller.yaml");
  const BalanceConfig& b = c.balance;
  EXPECT_EQ(c.gait.nominal_height_m, 0.40);  // the stand height
  EXPECT_EQ(b.com_margin_m, 0.05);
  EXPECT_EQ(b.shift_duration_s, 1.0);
  EXPECT_EQ(b.unload_duration_s, 0.3);
  EXPECT_EQ(b.lift_height_m, 0.08);
  EXPECT_EQ(b.lift_duration_s, 0.5);
  EXPECT_EQ(b.lower_duration_s, 0.6);
  EXPECT_EQ(b.press_depth_m, 0.02);
  EXPECT_EQ(b.reload_duration_s, 0.12);
  EXPECT_EQ(b.reload_force_n, 60.0);
  EXPECT_EQ(b.height_change_duration_s, 1.0);
}

TEST_F(ConfigLoaderTest, ShippedControllerHoldsTheBaseStateFilterFigures) {
  const BaseStateFilterConfig f =
      LoadControllerConfig(kConfigDir / "controller.yaml").estimation.base_state;
  EXPECT_EQ(f.accel_noise_mps2, 0.2);
  EXPECT_EQ(f.stance_foot_noise_m_per_sqrt_s, 0.002);
  EXPECT_EQ(f.swing_foot_noise_m_per_sqrt_s, 1.0);
  EXPECT_EQ(f.kinematics_noise_m, 0.003);
  EXPECT_EQ(f.stance_velocity_noise_mps, 0.05);
  EXPECT_EQ(f.swing_velocity_noise_mps, 1000.0);
  EXPECT_EQ(f.initial_position_sigma_m, 0.01);
  EXPECT_EQ(f.initial_velocity_sigma_mps, 0.05);
  EXPECT_EQ(f.max_dt_s, 0.05);
}

// One edit of the shipped controller.yaml and the message it must give.
struct BadValue {
  std::string from;  // unique in the shipped file
  std::string to;    // unique in the edited file; its line is the message's
  std::string message;  // after "<file>:<line>: "
};

TEST_F(ConfigLoaderTest, EachNewKeyRefusesAValueOutsideItsRange) {
  const std::vector<BadValue> cases = {
      {"wrench_weights: [1.0, 1.0, 1.0, 10.0,", "wrench_weights: [1.0, 0, 1.0, 10.0,",
       "wbc.wrench_weights[1]: out of range: got 0, allowed (0, 1e+06]"},
      {"max_compensated_force_n: 150.0", "max_compensated_force_n: -1",
       "wbc.max_compensated_force_n: out of range: got -1, allowed (0, 5000]"},
      {"max_compensated_torque_nm: 40.0", "max_compensated_torque_nm: 0",
       "wbc.max_compensated_torque_nm: out of range: got 0, allowed (0, 1000]"},
      {"torque_limit_fraction: 1.0", "torque_limit_fraction: 1.5",
       "wbc.torque_limit_fraction: out of range: got 1.5, allowed (0, 1]"},
      {"stance_release_speed_mps: 1.0", "stance_release_speed_mps: 0",
       "wbc.stance_release_speed_mps: out of range: got 0, allowed (0, 10]"},
      {"force_bias_weight: 0.001", "force_bias_weight: 0",
       "wbc.force_bias_weight: out of range: got 0, allowed (0, 1e+06]"},
      {"com_margin_m: 0.05", "com_margin_m: -0.01",
       "balance.com_margin_m: out of range: got -0.01, allowed [0, 0.2]"},
      {"shift_duration_s: 1.0           #", "shift_duration_s: 0           #",
       "balance.shift_duration_s: out of range: got 0, allowed (0, 10]"},
      {"unload_duration_s: 0.3", "unload_duration_s: 11",
       "balance.unload_duration_s: out of range: got 11, allowed (0, 10]"},
      {"lift_height_m: 0.08", "lift_height_m: 0.5",
       "balance.lift_height_m: out of range: got 0.5, allowed (0, 0.3]"},
      {"lift_duration_s: 0.5", "lift_duration_s: 0",
       "balance.lift_duration_s: out of range: got 0, allowed (0, 10]"},
      {"lower_duration_s: 0.6", "lower_duration_s: -0.6",
       "balance.lower_duration_s: out of range: got -0.6, allowed (0, 10]"},
      {"press_depth_m: 0.02             #", "press_depth_m: 0.2             #",
       "balance.press_depth_m: out of range: got 0.2, allowed [0, 0.1]"},
      {"reload_duration_s: 0.12", "reload_duration_s: 0",
       "balance.reload_duration_s: out of range: got 0, allowed (0, 10]"},
      {"reload_force_n: 60.0", "reload_force_n: 0",
       "balance.reload_force_n: out of range: got 0, allowed (0, 1000]"},
      {"height_change_duration_s: 1.0", "height_change_duration_s: 0",
       "balance.height_change_duration_s: out of range: got 0, allowed (0, 10]"},
      {"accel_noise_mps2: 0.2", "accel_noise_mps2: 0",
       "estimation.base_state.accel_noise_mps2: out of range: got 0, allowed (0, 100]"},
      {"stance_foot_noise_m_per_sqrt_s: 0.002", "stance_foot_noise_m_per_sqrt_s: 0",
       "estimation.base_state.stance_foot_noise_m_per_sqrt_s: out of range: got 0, allowed "
       "(0, 10]"},
      {"swing_foot_noise_m_per_sqrt_s: 1.0", "swing_foot_noise_m_per_sqrt_s: 200",
       "estimation.base_state.swing_foot_noise_m_per_sqrt_s: out of range: got 200, allowed "
       "(0, 100]"},
      {"kinematics_noise_m: 0.003", "kinematics_noise_m: 0",
       "estimation.base_state.kinematics_noise_m: out of range: got 0, allowed (0, 1]"},
      {"stance_velocity_noise_mps: 0.05", "stance_velocity_noise_mps: -1",
       "estimation.base_state.stance_velocity_noise_mps: out of range: got -1, allowed (0, 100]"},
      {"swing_velocity_noise_mps: 1000.0", "swing_velocity_noise_mps: 0",
       "estimation.base_state.swing_velocity_noise_mps: out of range: got 0, allowed (0, 1e+06]"},
      {"initial_position_sigma_m: 0.01", "initial_position_sigma_m: 0",
       "estimation.base_state.initial_position_sigma_m: out of range: got 0, allowed (0, 10]"},
      {"initial_velocity_sigma_mps: 0.05", "initial_velocity_sigma_mps: 20",
       "estimation.base_state.initial_velocity_sigma_mps: out of range: got 20, allowed (0, 10]"},
      {"max_dt_s: 0.05", "max_dt_s: 2",
       "estimation.base_state.max_dt_s: out of range: got 2, allowed (0, 1]"},
      // The probing walk's motions (probing/probing_machine.h).
      {"shift_duration_s: 1.0         #", "shift_duration_s: 0         #",
       "probing.shift_duration_s: out of range: got 0, allowed (0, 10]"},
      {"support_margin_m: 0.05        #", "support_margin_m: 0.3        #",
       "probing.support_margin_m: out of range: got 0.3, allowed [0, 0.2]"},
      {"swing_duration_s: 0.5", "swing_duration_s: -1",
       "probing.swing_duration_s: out of range: got -1, allowed (0, 10]"},
      {"blocked_contact_m: 0.05", "blocked_contact_m: 0",
       "probing.blocked_contact_m: out of range: got 0, allowed (0, 0.5]"},
      {"around_swing_duration_s: 0.4", "around_swing_duration_s: 0",
       "probing.around_swing_duration_s: out of range: got 0, allowed (0, 10]"},
      {"around_step_height_m: 0.03", "around_step_height_m: 0.5",
       "probing.around_step_height_m: out of range: got 0.5, allowed (0, 0.3]"},
      {"press_depth_m: 0.02           #", "press_depth_m: -0.01           #",
       "probing.press_depth_m: out of range: got -0.01, allowed [0, 0.1]"},
      {"descend_speed_mps: 0.1", "descend_speed_mps: 3",
       "probing.descend_speed_mps: out of range: got 3, allowed (0, 2]"},
      {"descend_depth_m: 0.15", "descend_depth_m: 0",
       "probing.descend_depth_m: out of range: got 0, allowed (0, 0.5]"},
      {"settle_s: 0.2", "settle_s: 6",
       "probing.settle_s: out of range: got 6, allowed [0, 5]"},
      {"leg_up_lift_m: 0.12", "leg_up_lift_m: 0.4",
       "probing.leg_up_lift_m: out of range: got 0.4, allowed (0, 0.3]"},
      {"leg_up_duration_s: 0.4", "leg_up_duration_s: 0",
       "probing.leg_up_duration_s: out of range: got 0, allowed (0, 10]"},
      {"planning_timeout_s: 5.0", "planning_timeout_s: 61",
       "probing.planning_timeout_s: out of range: got 61, allowed (0, 60]"},
      {"trusted_load_factor: 1.0", "trusted_load_factor: -1",
       "probing.trusted_load_factor: out of range: got -1, allowed [0, 10]"},
      {"stance_collapse_retakes: 0", "stance_collapse_retakes: 11",
       "probing.stance_collapse_retakes: out of range: got 11, allowed [0, 10]"},
      // The gyro bias learned from the attitude (estimation/gyro_bias.h).
      {"window_s: 2.0", "window_s: 0",
       "estimation.gyro_bias.window_s: out of range: got 0, allowed (0, 60]"},
      {"gain: 0.2 ", "gain: 1.5 ",
       "estimation.gyro_bias.gain: out of range: got 1.5, allowed [0, 1]"},
  };
  for (const BadValue& c : cases) {
    const std::string text = Replace(controller_text_, c.from, c.to);
    EXPECT_EQ(ControllerError(text), ControllerPrefix(LineOf(text, c.to)) + c.message) << c.to;
  }
}

TEST_F(ConfigLoaderTest, CompensateDisturbanceRefusesYes) {
  const std::string text =
      Replace(controller_text_, "compensate_disturbance: true", "compensate_disturbance: yes");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "compensate_disturbance: yes")) +
                "wbc.compensate_disturbance: wrong type: got yes, allowed true or false");
}

TEST_F(ConfigLoaderTest, NominalHeightOutsideTheStandRangeIsRefused) {
  const std::string text =
      Replace(controller_text_, "nominal_height_m: 0.40", "nominal_height_m: 0.8");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "nominal_height_m: 0.8")) +
                "gait.nominal_height_m: outside the WBC stand's height range: got 0.8, allowed "
                "(0.1, 0.7)");
}

TEST_F(ConfigLoaderTest, ReloadForceAtTheWbcForceLimitIsRefused) {
  const std::string text = Replace(controller_text_, "reload_force_n: 60.0", "reload_force_n: 400");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "reload_force_n: 400")) +
                "balance.reload_force_n: not below the WBC's normal-force limit: got 400, allowed "
                "< wbc.max_normal_force_n = 400");
}

TEST_F(ConfigLoaderTest, FilterGapShorterThanAWbcPeriodIsRefused) {
  const std::string text = Replace(controller_text_, "max_dt_s: 0.05", "max_dt_s: 0.001");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "max_dt_s: 0.001")) +
                "estimation.base_state.max_dt_s: shorter than one WBC period: got 0.001, allowed "
                ">= 1 / loops.wbc_rate_hz = 0.004");
}

TEST_F(ConfigLoaderTest, MalformedYamlNamesTheLine) {
  const std::string text = Replace(controller_text_, "q_joint: 20.0", "q_joint: 20.0: 3");
  const std::string message = ControllerError(text);
  const std::string prefix = ControllerPrefix(LineOf(text, "q_joint:")) + "YAML syntax error (";
  EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
  EXPECT_NE(message.find(", allowed valid YAML"), std::string::npos) << message;
}

TEST_F(ConfigLoaderTest, MissingFileIsRefusedWithItsPath) {
  EXPECT_EQ(ErrorOf([&] { LoadControllerConfig(dir_ / "absent.yaml"); }),
            (dir_ / "absent.yaml").string() +
                ": cannot open file: got a missing file, allowed an existing, readable YAML file");
}

TEST_F(ConfigLoaderTest, ReplyTimeoutOfAWholeWbcPeriodIsIncompatible) {
  const auto robot_path =
      Write("robot.yaml", Replace(robot_text_, "reply_timeout_ms: 2", "reply_timeout_ms: 4"));
  const auto controller_path = Write("controller.yaml", controller_text_);
  const RobotConfig r = LoadRobotConfig(robot_path);
  const ControllerConfig c = LoadControllerConfig(controller_path);
  EXPECT_EQ(ErrorOf([&] { CheckConfigsCompatible(r, c); }),
            robot_path.string() +
                ": reply_timeout_ms: not shorter than one WBC period: got 4, allowed < 4 (1000 / "
                "loops.wbc_rate_hz in " +
                controller_path.string() + ")");
}

TEST_F(ConfigLoaderTest, StandUpGainBeyondTheMotorsIsIncompatible) {
  const auto robot_path = Write("robot.yaml", robot_text_);
  const auto controller_path =
      Write("controller.yaml", Replace(controller_text_, "kp: 80.0", "kp: 600.0"));
  const RobotConfig r = LoadRobotConfig(robot_path);
  const ControllerConfig c = LoadControllerConfig(controller_path);
  EXPECT_EQ(ErrorOf([&] { CheckConfigsCompatible(r, c); }),
            controller_path.string() +
                ": stand_up.kp: outside the gain range of a motor model: got 600, allowed [0, 500] "
                "(motor_models[0] 'aliengo_hip_thigh' in " +
                robot_path.string() + ")");
}

// ---- every key of the shipped files, mutated in turn ----

// A key path as segments: map keys and list indices.
using Segment = std::variant<std::string, std::size_t>;
using Segments = std::vector<Segment>;

std::string PathText(const Segments& path) {
  std::string out;
  for (const Segment& s : path) {
    if (const auto* key = std::get_if<std::string>(&s)) {
      out += (out.empty() ? "" : ".") + *key;
    } else {
      out += "[" + std::to_string(std::get<std::size_t>(s)) + "]";
    }
  }
  return out;
}

// Calls `visit(path, node)` for every node below `node`, parents before children.
void Walk(const YAML::Node& node, Segments& path,
          const std::function<void(const Segments&, const YAML::Node&)>& visit) {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      path.emplace_back(it->first.Scalar());
      visit(path, it->second);
      Walk(it->second, path, visit);
      path.pop_back();
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      path.emplace_back(i);
      visit(path, node[i]);
      Walk(node[i], path, visit);
      path.pop_back();
    }
  }
}

// A deep copy of `root` in which `edit` is applied to the parent of `path` and its last segment.
YAML::Node Edited(const YAML::Node& root, const Segments& path,
                  const std::function<void(YAML::Node&, const Segment&)>& edit) {
  YAML::Node copy = YAML::Clone(root);
  YAML::Node parent = copy;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Segment& s = path[i];
    // reset() rebinds; operator= would overwrite the parent's content (yaml-cpp semantics).
    parent.reset(std::holds_alternative<std::string>(s) ? parent[std::get<std::string>(s)]
                                                        : parent[std::get<std::size_t>(s)]);
  }
  edit(parent, path.back());
  return copy;
}

std::string Emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

struct FileUnderTest {
  const char* name;
  std::function<void(const std::filesystem::path&)> load;
};

void PrintTo(const FileUnderTest& file, std::ostream* os) { *os << file.name; }

class EveryKeyTest : public ConfigLoaderTest, public ::testing::WithParamInterface<FileUnderTest> {
 protected:
  // Each case: (key path, message of loading root with one edit), for all nodes `select` picks.
  std::vector<std::pair<std::string, std::string>> Mutate(
      const std::function<bool(const Segments&, const YAML::Node&)>& select,
      const std::function<void(YAML::Node&, const Segment&)>& edit) {
    const std::string text =
        GetParam().name == std::string("robot.yaml") ? robot_text_ : controller_text_;
    const YAML::Node root = YAML::Load(text);
    std::vector<Segments> paths;
    Segments path;
    Walk(root, path, [&](const Segments& p, const YAML::Node& node) {
      if (select(p, node)) paths.push_back(p);
    });
    EXPECT_GT(paths.size(), 10u);
    std::vector<std::pair<std::string, std::string>> out;
    for (const Segments& p : paths) {
      const auto file = Write(GetParam().name, Emit(Edited(root, p, edit)));
      out.emplace_back(PathText(p), ErrorOf([&] { GetParam().load(file); }));
    }
    return out;
  }
};

bool IsMapKey(const Segments& path) { return std::holds_alternative<std::string>(path.back()); }

TEST_P(EveryKeyTest, EveryKeyIsRequired) {
  const auto cases =
      Mutate([](const Segments& p, const YAML::Node&) { return IsMapKey(p); },
             [](YAML::Node& parent, const Segment& s) { parent.remove(std::get<std::string>(s)); });
  for (const auto& [path, message] : cases) {
    EXPECT_NE(message.find(": " + path + ": missing required key: got nothing"), std::string::npos)
        << path << " -> " << message;
  }
}

TEST_P(EveryKeyTest, EveryValueRefusesAMap) {
  const auto cases = Mutate([](const Segments&, const YAML::Node& node) { return node.IsScalar(); },
                            [](YAML::Node& parent, const Segment& s) {
                              YAML::Node map;
                              map["a"] = 1;
                              if (const auto* key = std::get_if<std::string>(&s)) {
                                parent[*key] = map;
                              } else {
                                parent[std::get<std::size_t>(s)] = map;
                              }
                            });
  for (const auto& [path, message] : cases) {
    EXPECT_NE(message.find(": " + path + ": wrong type: got a map, allowed "), std::string::npos)
        << path << " -> " << message;
  }
}

TEST_P(EveryKeyTest, EveryNumberRefusesAHugeValue) {
  const auto cases = Mutate(
      [](const Segments&, const YAML::Node& node) {
        return node.IsScalar() && !node.Scalar().empty() &&
               (std::isdigit(static_cast<unsigned char>(node.Scalar()[0])) ||
                node.Scalar()[0] == '-');
      },
      [](YAML::Node& parent, const Segment& s) {
        if (const auto* key = std::get_if<std::string>(&s)) {
          parent[*key] = 1000000000;
        } else {
          parent[std::get<std::size_t>(s)] = 1000000000;
        }
      });
  for (const auto& [path, message] : cases) {
    EXPECT_NE(message.find(": " + path + ": out of range: got 1000000000, allowed "),
              std::string::npos)
        << path << " -> " << message;
  }
}

TEST_P(EveryKeyTest, EveryMapRefusesAnUnknownKey) {
  const auto cases = Mutate([](const Segments&, const YAML::Node& node) { return node.IsMap(); },
                            [](YAML::Node& parent, const Segment& s) {
                              YAML::Node map = std::holds_alternative<std::string>(s)
                                                   ? parent[std::get<std::string>(s)]
                                                   : parent[std::get<std::size_t>(s)];
                              map["bogus_key"] = 1;
                            });
  for (const auto& [path, message] : cases) {
    EXPECT_NE(
        message.find(": " + path + ".bogus_key: unknown key: got bogus_key, allowed one of {"),
        std::string::npos)
        << path << " -> " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedFiles, EveryKeyTest,
                         ::testing::Values(FileUnderTest{"robot.yaml",
                                                         [](const std::filesystem::path& p) {
                                                           LoadRobotConfig(p);
                                                         }},
                                           FileUnderTest{"controller.yaml",
                                                         [](const std::filesystem::path& p) {
                                                           LoadControllerConfig(p);
                                                         }}),
                         [](const ::testing::TestParamInfo<FileUnderTest>& param_info) {
                           const std::string name = param_info.param.name;
                           return name.substr(0, name.find("."));
                         });


// ---- the terrain section (elevation map and VFA) ----

TEST_F(ConfigLoaderTest, ShippedControllerHoldsTheTerrainFigures) {
  const TerrainConfig t = LoadControllerConfig(kConfigDir / "controller.yaml").terrain;
  EXPECT_EQ(t.map.frame, "odom");
  EXPECT_EQ(t.map.max_age_s, 0.5);
  EXPECT_EQ(t.map.min_resolution_m, 0.005);
  EXPECT_EQ(t.map.max_resolution_m, 0.2);
  EXPECT_TRUE(t.vfa.enabled);
  EXPECT_EQ(t.vfa.window_cells, 15);  // the paper's 15 x 15 foothold height map
  EXPECT_EQ(t.vfa.edge_radius_m, 0.05);
  EXPECT_EQ(t.vfa.swing_tolerance_m, 0.01);
}

TEST_F(ConfigLoaderTest, EvenVfaWindowIsRefused) {
  const std::string text = Replace(controller_text_, "window_cells: 15", "window_cells: 14");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "window_cells: 14")) +
                "terrain.vfa.window_cells: even (the reference needs a centre cell): got 14, "
                "allowed an odd integer in [3, 31]");
}

TEST_F(ConfigLoaderTest, VfaReachBeyondTheProbingLegExtensionIsRefused) {
  const std::string text =
      Replace(controller_text_, "min_leg_extension_m: 0.15", "min_leg_extension_m: 0.5");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "min_leg_extension_m: 0.5")) +
                "terrain.vfa.min_leg_extension_m: out of range: got 0.5, allowed [0, 0.46)");
}

TEST_F(ConfigLoaderTest, MapResolutionRangeInTheWrongOrderIsRefused) {
  const std::string text =
      Replace(controller_text_, "min_resolution_m: 0.005", "min_resolution_m: 0.3");
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "min_resolution_m: 0.3")) +
                "terrain.map.min_resolution_m: out of range: got 0.3, allowed (0, 0.2]");
}

TEST_F(ConfigLoaderTest, MapFrameNameTooLongForAMapIsRefused) {
  const std::string name(32, 'f');
  const std::string text = Replace(controller_text_, "frame: odom", "frame: " + name);
  EXPECT_EQ(ControllerError(text),
            ControllerPrefix(LineOf(text, "frame: fff")) + "terrain.map.frame: not a frame name: got " +
                name + ", allowed 1 to 31 characters");
}

}  // namespace
}  // namespace surefoot::config
