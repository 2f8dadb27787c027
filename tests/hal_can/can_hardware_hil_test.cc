// CanHardware over a real vcan0 against FakeMotors (the real MIT protocol, answered by a thread):
// activation, the joint <-> motor mapping, damping and exit, the not-reporting fault, garbage frames,
// bus-off, and no allocation in the cycle.

#include "hal/can/can_hardware.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "tests/hal_can/alloc_counter.h"
#include "tests/hal_can/fake_motors.h"
#include "tests/hal_can/test_config.h"
#include "tests/hal_can/vcan.h"

namespace surefoot::hal::can {
namespace {

using testing::FakeMotors;

constexpr const char* kBus = "vcan0";
constexpr double kPositionQuantum = 25.0 / 65535.0;
constexpr double kVelocityQuantum = 130.0 / 4095.0;
constexpr double kTorqueQuantum = 36.0 / 4095.0;
constexpr double kGainQuantum = 500.0 / 4095.0;
constexpr double kKdQuantum = 5.0 / 4095.0;

// Waits up to a second for `done`, which a helper thread makes true.
template <typename Done>
bool Eventually(Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return done();
}

FakeMotors::Motor MotorState(int j) { return {0.05 * (j + 1) - 0.3, 0.1 * j - 0.5, 0.2 * j - 1.0}; }

class CanHardwareHil : public ::testing::Test {
 protected:
  void SetUp() override {
    SUREFOOT_NEED_VCAN(kBus);
    config_ = testing::OneBusConfig(kBus);
    // Generous for a loaded machine or an emulated CPU; the silent-bus test waits it out each cycle.
    config_.reply_timeout = std::chrono::milliseconds(20);
    fake_ = std::make_unique<FakeMotors>(kBus, 0, testing::TestMotorModel(), ReplyFormat::kTemperatureError,
                                         config_.imu.base_id);
  }

  void StartFake(int motors = kNumJoints) {
    for (int j = 0; j < motors; ++j) fake_->Add(static_cast<std::uint8_t>(j + 1), MotorState(j));
    fake_->Start();
  }

  // Init, Configure and Activate; the first Read after it.
  void Stand() {
    hw_ = std::make_unique<CanHardware>(config_);
    ASSERT_EQ(hw_->Init(), TransitionStatus::kOk) << hw_->last_error();
    ASSERT_EQ(hw_->Configure(), TransitionStatus::kOk) << hw_->last_error();
    ASSERT_EQ(hw_->Activate(), TransitionStatus::kOk) << hw_->last_error();
    ASSERT_EQ(hw_->Read(&state_), CycleStatus::kOk) << hw_->last_error();
  }

  double Direction(int j) const { return config_.joints[j].direction; }
  double Offset(int j) const { return config_.joints[j].zero_offset; }
  std::uint8_t Id(int j) const { return static_cast<std::uint8_t>(config_.joints[j].motor_id); }

  config::RobotConfig config_;
  std::unique_ptr<FakeMotors> fake_;
  std::unique_ptr<CanHardware> hw_;
  RobotState state_;
};

TEST_F(CanHardwareHil, ActivateEntersMotorModeAndHoldsTheMeasuredState) {
  StartFake();
  Stand();
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(fake_->enters(Id(j)), 1) << j;
    const JointCommand& hold = hw_->last_command().joints[j];
    EXPECT_EQ(hold.mode, CommandMode::kOff);
    EXPECT_EQ(hold.position, state_.joints[j].position);
    const MotorCommand sent = fake_->last_command(Id(j));
    EXPECT_NEAR(sent.position, MotorState(j).position, 2 * kPositionQuantum) << j;
    EXPECT_EQ(sent.kp, 0.0);
    EXPECT_EQ(sent.kd, 0.0);
  }
}

TEST_F(CanHardwareHil, ReadMapsRepliesWithDirectionAndOffset) {
  StartFake();
  Stand();
  for (int j = 0; j < kNumJoints; ++j) {
    const FakeMotors::Motor m = MotorState(j);
    const JointState& s = state_.joints[j];
    EXPECT_NEAR(s.position, Direction(j) * m.position + Offset(j), kPositionQuantum) << j;
    EXPECT_NEAR(s.velocity, Direction(j) * m.velocity, kVelocityQuantum) << j;
    EXPECT_NEAR(s.torque, Direction(j) * m.torque, kTorqueQuantum) << j;
    EXPECT_DOUBLE_EQ(s.temperature, 40.0);
    EXPECT_EQ(s.faults, kJointOk);
  }
  EXPECT_TRUE(state_.imu.valid);
  EXPECT_NEAR(state_.imu.accel_B[2], 9.81, kImuAccelLsb);
}

TEST_F(CanHardwareHil, WriteSendsMotorSideCommands) {
  StartFake();
  Stand();
  RobotCommand command;
  for (auto& c : command.joints) c = {CommandMode::kPd, 0.2, 0.3, 30.0, 0.8, 1.5};
  ASSERT_EQ(hw_->Write(command), CycleStatus::kOk);
  ASSERT_EQ(hw_->Read(&state_), CycleStatus::kOk) << hw_->last_error();
  for (int j = 0; j < kNumJoints; ++j) {
    const MotorCommand m = fake_->last_command(Id(j));
    EXPECT_NEAR(m.position, Direction(j) * (0.2 - Offset(j)), kPositionQuantum) << j;
    EXPECT_NEAR(m.velocity, Direction(j) * 0.3, kVelocityQuantum) << j;
    EXPECT_NEAR(m.kp, 30.0, kGainQuantum);
    EXPECT_NEAR(m.kd, 0.8, kKdQuantum);
    EXPECT_NEAR(m.torque, Direction(j) * 1.5, kTorqueQuantum) << j;
  }
}

TEST_F(CanHardwareHil, DeactivateDampsThenExitsMotorMode) {
  StartFake();
  Stand();
  ASSERT_EQ(hw_->Deactivate(), TransitionStatus::kOk) << hw_->last_error();
  EXPECT_EQ(hw_->lifecycle(), Lifecycle::kInactive);
  for (int j = 0; j < kNumJoints; ++j) {
    const MotorCommand damp = fake_->last_command(Id(j));
    EXPECT_EQ(damp.kp, 0.0);
    EXPECT_NEAR(damp.kd, CanHardwareOptions{}.damping_kd, kKdQuantum);
    EXPECT_EQ(fake_->exits(Id(j)), 1) << j;
  }
}

TEST_F(CanHardwareHil, ActivateRefusesWhenAMotorIsMissing) {
  StartFake(kNumJoints - 1);
  hw_ = std::make_unique<CanHardware>(config_);
  ASSERT_EQ(hw_->Init(), TransitionStatus::kOk);
  ASSERT_EQ(hw_->Configure(), TransitionStatus::kOk) << hw_->last_error();
  EXPECT_EQ(hw_->Activate(), TransitionStatus::kError);
  EXPECT_NE(hw_->last_error().find("no reply to enter-motor-mode within 200 ms from RL_calf_joint "
                                   "(bus 0 'vcan0', motor id 12)"),
            std::string::npos)
      << hw_->last_error();
  EXPECT_EQ(hw_->lifecycle(), Lifecycle::kInactive);
  EXPECT_TRUE(Eventually([&] { return fake_->exits(1) == 1; }));  // Activate does not wait for these
}

TEST_F(CanHardwareHil, SilentBusRaisesTheFaultAfterMaxMissedReplies) {
  StartFake();
  Stand();
  fake_->set_silent(true);
  const RobotCommand hold = hw_->last_command();
  for (int cycle = 1; cycle < config_.max_missed_replies; ++cycle) {
    ASSERT_EQ(hw_->Write(hold), CycleStatus::kOk);
    ASSERT_EQ(hw_->Read(&state_), CycleStatus::kDegraded) << "cycle " << cycle;
    EXPECT_EQ(hw_->missed_replies(0), cycle);
    EXPECT_EQ(state_.joints[0].faults & kNotReporting, 0u);
    EXPECT_FALSE(std::isnan(state_.joints[0].position));
  }
  ASSERT_EQ(hw_->Write(hold), CycleStatus::kOk);
  ASSERT_EQ(hw_->Read(&state_), CycleStatus::kError);
  for (const JointState& s : state_.joints) {
    EXPECT_EQ(s.faults, kNotReporting);
    EXPECT_TRUE(std::isnan(s.position));
  }
  EXPECT_NE(hw_->last_error().find("no reply for 5 successive cycles"), std::string::npos) << hw_->last_error();
}

TEST_F(CanHardwareHil, NotReportingStaysLatchedWhenRepliesResume) {
  StartFake();
  Stand();
  fake_->set_silent(true);
  const RobotCommand hold = hw_->last_command();
  for (int cycle = 0; cycle < config_.max_missed_replies; ++cycle) {
    hw_->Write(hold);
    hw_->Read(&state_);
  }
  fake_->set_silent(false);
  hw_->Write(hold);
  EXPECT_EQ(hw_->Read(&state_), CycleStatus::kError);
  EXPECT_EQ(state_.joints[3].faults, kNotReporting);
}

// Frames sent raw, so that flags CanFrame cannot carry (error frames) go out too.
class RawSender {
 public:
  RawSender() {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(kBus));
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~RawSender() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool Send(canid_t id, std::uint8_t dlc, std::array<std::uint8_t, 8> data = {}) {
    can_frame f{};
    f.can_id = id;
    f.can_dlc = dlc;
    std::memcpy(f.data, data.data(), 8);
    return ok_ && ::write(fd_, &f, sizeof(f)) == static_cast<ssize_t>(sizeof(f));
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

TEST_F(CanHardwareHil, GarbageFramesAreCountedAndIgnored) {
  StartFake();
  Stand();
  const RobotState before = state_;
  RawSender garbage;
  ASSERT_TRUE(garbage.Send(0x555, 8));                          // nobody's id
  ASSERT_TRUE(garbage.Send(0x000, 3, {0x01}));                  // a reply too short
  ASSERT_TRUE(garbage.Send(0x000, 6, {99, 0x10, 0x20}));        // a motor this bus does not have
  ASSERT_TRUE(garbage.Send(0x000 | CAN_EFF_FLAG, 6, {0x01}));  // extended id
  ASSERT_TRUE(garbage.Send(0x000 | CAN_RTR_FLAG, 0));          // remote frame
  ASSERT_TRUE(garbage.Send(0x101, 2));                          // an IMU frame too short
  constexpr std::uint64_t kGarbage = 6;
  const RobotCommand hold = hw_->last_command();
  for (int cycle = 0; cycle < 50 && hw_->counters(0).garbage_frames < kGarbage; ++cycle) {
    ASSERT_EQ(hw_->Write(hold), CycleStatus::kOk);
    ASSERT_EQ(hw_->Read(&state_), CycleStatus::kOk) << hw_->last_error();
  }
  EXPECT_EQ(hw_->counters(0).garbage_frames, kGarbage);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(state_.joints[j].position, before.joints[j].position) << j;
    EXPECT_EQ(state_.joints[j].faults, kJointOk);
  }
}

TEST_F(CanHardwareHil, BusOffIsAnErrorUntilTheControllerRestarts) {
  StartFake();
  Stand();
  RawSender bus;
  if (!bus.Send(CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC)) {
    GTEST_SKIP() << "this kernel does not let a socket send an error frame on " << kBus;
  }
  const RobotCommand hold = hw_->last_command();
  hw_->Write(hold);
  EXPECT_EQ(hw_->Read(&state_), CycleStatus::kError);
  EXPECT_NE(state_.joints[0].faults & kBusError, 0u);
  EXPECT_NE(hw_->last_error().find("bus 0 'vcan0': bus-off"), std::string::npos) << hw_->last_error();
  hw_->Write(hold);
  EXPECT_EQ(hw_->Read(&state_), CycleStatus::kError);  // latched
  ASSERT_TRUE(bus.Send(CAN_ERR_FLAG | CAN_ERR_RESTARTED, CAN_ERR_DLC));
  hw_->Write(hold);
  EXPECT_EQ(hw_->Read(&state_), CycleStatus::kDegraded);  // the restart frame itself
  hw_->Write(hold);
  EXPECT_EQ(hw_->Read(&state_), CycleStatus::kOk);
  EXPECT_EQ(hw_->counters(0).error_frames, 2u);
}

TEST_F(CanHardwareHil, CycleAllocatesNothing) {
  StartFake();
  Stand();
  RobotCommand command;
  for (auto& c : command.joints) c = {CommandMode::kPd, 0.1, 0.0, 20.0, 0.5, 0.0};
  int ok = 0;
  const std::size_t before = surefoot::testing::AllocationCount();
  for (int cycle = 0; cycle < 1000; ++cycle) {
    hw_->Write(command);
    ok += hw_->Read(&state_) == CycleStatus::kOk ? 1 : 0;
  }
  EXPECT_EQ(surefoot::testing::AllocationCount(), before);
  // Most cycles took the whole path (every reply in time); not all need to in a loaded VM, where
  // the fake motors' thread may miss a reply timeout now and then.
  EXPECT_GT(ok, 500);
}

}  // namespace
}  // namespace surefoot::hal::can

namespace surefoot::hal::can {
namespace {

// The default layout: one bus per leg, motors 1..3 (hip, thigh, calf) on each, as on the Mini Cheetah.
TEST(CanHardwareHilFourBuses, StandsOneBusPerLeg) {
  SUREFOOT_NEED_VCAN(kBus);
  const char* const kBuses[] = {"vcan0", "vcan1", "vcan2", "vcan3"};
  for (const char* bus : kBuses) {
    const std::string why = testing::VcanUnavailableReason(bus);
    if (!why.empty()) GTEST_SKIP() << why << " (the VM runner and run-hil-tests.sh create vcan0..vcan3)";
  }
  config::RobotConfig config = testing::OneBusConfig(kBus);
  config.reply_timeout = std::chrono::milliseconds(20);
  config.buses.resize(4);
  for (int b = 0; b < 4; ++b) config.buses[b].interface = kBuses[b];
  for (int j = 0; j < kNumJoints; ++j) {
    config.joints[j].bus = j / 3;
    config.joints[j].motor_id = j % 3 + 1;
  }
  std::vector<std::unique_ptr<FakeMotors>> fakes;
  for (int b = 0; b < 4; ++b) {
    fakes.push_back(std::make_unique<FakeMotors>(kBuses[b], 0, testing::TestMotorModel(),
                                                 ReplyFormat::kBasic, b == 0 ? config.imu.base_id : -1));
    for (int m = 0; m < 3; ++m) fakes[b]->Add(static_cast<std::uint8_t>(m + 1), MotorState(3 * b + m));
    fakes[b]->Start();
  }
  CanHardware hw(config);
  ASSERT_EQ(hw.Init(), TransitionStatus::kOk) << hw.last_error();
  ASSERT_EQ(hw.Configure(), TransitionStatus::kOk) << hw.last_error();
  ASSERT_EQ(hw.Activate(), TransitionStatus::kOk) << hw.last_error();
  RobotState state;
  ASSERT_EQ(hw.Read(&state), CycleStatus::kOk) << hw.last_error();
  for (int j = 0; j < kNumJoints; ++j) {
    const double d = config.joints[j].direction;
    EXPECT_NEAR(state.joints[j].position, d * MotorState(j).position + config.joints[j].zero_offset,
                kPositionQuantum) << j;
    EXPECT_TRUE(std::isnan(state.joints[j].temperature));  // 6-byte replies carry none
  }
  for (int b = 0; b < 4; ++b) {
    EXPECT_EQ(hw.counters(b).garbage_frames, 0u) << b;
    EXPECT_EQ(hw.counters(b).replies, 6u) << b;  // enter-motor-mode and the hold command, 3 motors
  }
}

}  // namespace
}  // namespace surefoot::hal::can
