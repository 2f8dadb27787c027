// Random and malformed frames into every parser (seeded, 100k frames each): they never crash, never
// yield a value outside the configured range, and NaN appears exactly where a value is not reported.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hal/can/imu_protocol.h"
#include "hal/can/mit_protocol.h"

namespace surefoot::hal::can {
namespace {

constexpr int kFrames = 100000;
constexpr std::uint32_t kHost = 0x20;

// An asymmetric model, so that a mix-up of min and max would show.
config::MotorModel Asymmetric() {
  config::MotorModel m;
  m.name = "asym";
  m.p_min = -3.0;
  m.p_max = 9.0;
  m.v_min = -10.0;
  m.v_max = 30.0;
  m.kp_min = 0.0;
  m.kp_max = 200.0;
  m.kd_min = 0.0;
  m.kd_max = 8.0;
  m.t_min = -40.0;
  m.t_max = 25.0;
  return m;
}

// Frames biased towards the interesting cases: the host id, plausible lengths, flag bits, garbage DLCs.
CanFrame RandomFrame(std::mt19937& rng) {
  std::uniform_int_distribution<int> byte(0, 255), pick(0, 9), dlc(0, 15), id(0, 0x7FF);
  CanFrame f;
  f.id = pick(rng) < 6 ? kHost : static_cast<std::uint32_t>(id(rng));
  f.dlc = static_cast<std::uint8_t>(pick(rng) < 7 ? 6 + pick(rng) % 3 : dlc(rng));
  f.extended = pick(rng) == 0;
  f.remote = pick(rng) == 0;
  for (auto& b : f.data) b = static_cast<std::uint8_t>(byte(rng));
  return f;
}

bool In(double x, double lo, double hi) { return !std::isnan(x) && x >= lo && x <= hi; }

TEST(FrameFuzz, ReplyParserStaysInRange) {
  std::mt19937 rng(20250101);
  const config::MotorModel m = Asymmetric();
  int accepted = 0;
  for (int i = 0; i < kFrames; ++i) {
    const CanFrame f = RandomFrame(rng);
    const MotorReply r = DecodeReply(f, kHost, m);
    const bool well_formed = !f.extended && !f.remote && f.id == kHost && f.dlc >= 6 && f.dlc <= 8;
    ASSERT_EQ(r.status == FrameStatus::kOk, well_formed) << "frame " << i;
    if (!well_formed) {
      ASSERT_TRUE(std::isnan(r.position) && std::isnan(r.velocity) && std::isnan(r.torque) &&
                  std::isnan(r.voltage) && std::isnan(r.temperature));
      continue;
    }
    ++accepted;
    ASSERT_TRUE(In(r.position, m.p_min, m.p_max)) << r.position;
    ASSERT_TRUE(In(r.velocity, m.v_min, m.v_max)) << r.velocity;
    ASSERT_TRUE(In(r.torque, m.t_min, m.t_max)) << r.torque;
    ASSERT_EQ(std::isnan(r.voltage), f.dlc != 7);
    if (f.dlc == 7) {
      ASSERT_TRUE(In(r.voltage, 0.0, kVoltageMax));
    }
    ASSERT_EQ(std::isnan(r.temperature), f.dlc != 8);
    if (f.dlc == 8) {
      ASSERT_TRUE(In(r.temperature, 0.0, 255.0));
    }
  }
  EXPECT_GT(accepted, kFrames / 4);  // the generator exercised the accepting path too
}

TEST(FrameFuzz, CommandParserStaysInRange) {
  std::mt19937 rng(42);
  const config::MotorModel m = Asymmetric();
  for (int i = 0; i < kFrames; ++i) {
    const CanFrame f = RandomFrame(rng);
    const CommandFrame c = DecodeCommand(f, m);
    if (c.status != FrameStatus::kOk || c.special != SpecialCommand::kNone) continue;
    ASSERT_EQ(f.dlc, 8);
    ASSERT_TRUE(In(c.command.position, m.p_min, m.p_max));
    ASSERT_TRUE(In(c.command.velocity, m.v_min, m.v_max));
    ASSERT_TRUE(In(c.command.kp, m.kp_min, m.kp_max));
    ASSERT_TRUE(In(c.command.kd, m.kd_min, m.kd_max));
    ASSERT_TRUE(In(c.command.torque, m.t_min, m.t_max));
  }
}

TEST(FrameFuzz, ImuAssemblerYieldsUnitQuaternionsAndBoundedRates) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> part(0, 2), counter(0, 3);
  ImuAssembler imu(0x100);
  int samples = 0;
  for (int i = 0; i < kFrames; ++i) {
    CanFrame f = RandomFrame(rng);
    f.id = 0x100 + static_cast<std::uint32_t>(part(rng));
    f.data[6] = static_cast<std::uint8_t>(counter(rng));  // few counters, so that samples complete
    if (f.id == 0x100) f.data[7] &= 0x03;  // mostly valid index bytes
    else f.data[7] = i % 5 == 0 ? f.data[7] : 0;
    imu.Feed(f);
    ImuState s;
    if (!imu.TakeSample(&s)) continue;
    ++samples;
    ASSERT_TRUE(s.valid);
    double norm = 0.0;
    for (double c : s.quaternion_WB) {
      ASSERT_TRUE(In(c, -1.0, 1.0));
      norm += c * c;
    }
    ASSERT_NEAR(norm, 1.0, 1e-9);
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(In(s.gyro_B[k], -32768 * kImuGyroLsb, 32767 * kImuGyroLsb));
      ASSERT_TRUE(In(s.accel_B[k], -32768 * kImuAccelLsb, 32767 * kImuAccelLsb));
    }
  }
  EXPECT_GT(samples, 100);
}

}  // namespace
}  // namespace surefoot::hal::can
