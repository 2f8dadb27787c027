// The IMU frames of hal/can/README.md: layout, round trip, and assembly from matching counters only.

#include "hal/can/imu_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace surefoot::hal::can {
namespace {

constexpr std::uint32_t kBase = 0x100;

ImuSample Sample() {
  ImuSample s;
  s.quaternion_WB = {0.9, 0.1, -0.3, 0.2};  // not normalised on purpose
  s.gyro_B = {0.5, -1.25, 3.0};
  s.accel_B = {0.2, -0.4, 9.81};
  return s;
}

TEST(EncodeImuSample, GoldenLayout) {
  ImuSample s;
  s.quaternion_WB = {1.0, 0.0, 0.0, 0.0};
  s.gyro_B = {1.0, -1.0, 0.0};
  s.accel_B = {0.0, 0.0, 9.8};
  const auto f = EncodeImuSample(s, 0x2A, kBase);
  EXPECT_EQ(f[0].id, kBase);
  EXPECT_EQ(f[1].id, kBase + 1);
  EXPECT_EQ(f[2].id, kBase + 2);
  // x, y, z zero; counter; largest component index 0 (w)
  EXPECT_EQ(f[0].data, (std::array<std::uint8_t, 8>{0, 0, 0, 0, 0, 0, 0x2A, 0}));
  // 1.0 rad/s = 1000 counts = 03E8, -1000 = FC18
  EXPECT_EQ(f[1].data, (std::array<std::uint8_t, 8>{0x03, 0xE8, 0xFC, 0x18, 0, 0, 0x2A, 0}));
  // 9.8 m/s^2 = 2450 counts = 0992
  EXPECT_EQ(f[2].data, (std::array<std::uint8_t, 8>{0, 0, 0, 0, 0x09, 0x92, 0x2A, 0}));
}

TEST(ImuAssembler, RoundTripWithinOneCount) {
  ImuAssembler imu(kBase);
  const ImuSample in = Sample();
  for (const CanFrame& f : EncodeImuSample(in, 7, kBase)) ASSERT_EQ(imu.Feed(f), FrameStatus::kOk);
  ImuState out;
  ASSERT_TRUE(imu.TakeSample(&out));
  const double n = std::sqrt(0.81 + 0.01 + 0.09 + 0.04);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.quaternion_WB[i], in.quaternion_WB[i] / n, 3e-5);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.gyro_B[i], in.gyro_B[i], kImuGyroLsb / 2);
    EXPECT_NEAR(out.accel_B[i], in.accel_B[i], kImuAccelLsb / 2);
  }
  EXPECT_FALSE(imu.TakeSample(&out));  // one sample is taken once
}

TEST(ImuAssembler, NegativeLargestComponentIsTheSameRotation) {
  ImuAssembler imu(kBase);
  ImuSample in = Sample();
  for (double& c : in.quaternion_WB) c = -c;
  for (const CanFrame& f : EncodeImuSample(in, 1, kBase)) imu.Feed(f);
  ImuState out;
  ASSERT_TRUE(imu.TakeSample(&out));
  EXPECT_GT(out.quaternion_WB[0], 0.0);
}

TEST(ImuAssembler, MismatchedCountersMakeNoSample) {
  ImuAssembler imu(kBase);
  const auto a = EncodeImuSample(Sample(), 1, kBase);
  const auto b = EncodeImuSample(Sample(), 2, kBase);
  imu.Feed(a[0]);
  imu.Feed(a[1]);
  imu.Feed(b[2]);  // accelerometer of the next sample: its gyro and quaternion were lost
  ImuState out;
  EXPECT_FALSE(imu.TakeSample(&out));
  imu.Feed(b[0]);
  imu.Feed(b[1]);
  EXPECT_TRUE(imu.TakeSample(&out));
}

TEST(ImuAssembler, RefusesReservedBitsAndOverlongQuaternions) {
  ImuAssembler imu(kBase);
  auto f = EncodeImuSample(Sample(), 3, kBase);
  f[1].data[7] = 1;
  EXPECT_EQ(imu.Feed(f[1]), FrameStatus::kBadValue);
  f[0].data = {0x7F, 0xFF, 0x7F, 0xFF, 0x7F, 0xFF, 3, 0};  // three components of 0.707: norm 1.22
  EXPECT_EQ(imu.Feed(f[0]), FrameStatus::kBadValue);
  f[2].dlc = 6;
  EXPECT_EQ(imu.Feed(f[2]), FrameStatus::kWrongLength);
}

TEST(ImuAssembler, OwnsOnlyItsThreeIds) {
  ImuAssembler imu(kBase);
  CanFrame f;
  f.id = kBase + 3;
  EXPECT_FALSE(imu.Owns(f));
  f.id = kBase + 2;
  EXPECT_TRUE(imu.Owns(f));
}

}  // namespace
}  // namespace surefoot::hal::can
