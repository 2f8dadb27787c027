// The WBC tracking a given base reference in the simulator: roll, pitch and height sinusoids
// (0.5 Hz, two periods each). The RMS errors against the reference are printed and bounded.

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "tests/integration/wbc_sim_rig.h"

namespace surefoot::wbc {
namespace {

using testing::WbcSimRig;

enum class Axis { kRoll, kPitch, kHeight };

// Tracks amplitude * sin(2 pi f t) on one axis for two periods; returns the RMS error (rad or m)
// of the true base against it.
double TrackSinusoid(Axis axis, double amplitude, std::uint64_t seed) {
  constexpr double kFrequency = 0.5;
  constexpr double kDuration = 4.0;
  const double omega = 2.0 * std::numbers::pi * kFrequency;
  WbcSimRig rig(seed);
  rig.RunUntilWbc(1.5);
  BalanceModes& modes = rig.controller().modes();
  const WbcReference base = modes.stand_reference();
  const double z0_true = rig.truth().X_WB.translation().z();
  const double yaw0 = testing::RollPitchYaw(base.R_WB).z();
  const Eigen::Matrix3d R_yaw = Eigen::AngleAxisd(yaw0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  modes.SetTrackingReference(base);
  EXPECT_TRUE(modes.RequestTrack());
  const auto t0 = rig.world().time();
  double sum_sq = 0.0;
  int n = 0;
  for (long i = 0; i < std::lround(kDuration * 250.0); ++i) {
    const double t = std::chrono::duration<double>(rig.world().time() - t0).count();
    const double s = amplitude * std::sin(omega * t);
    const double ds = amplitude * omega * std::cos(omega * t);
    const double dds = -amplitude * omega * omega * std::sin(omega * t);
    WbcReference reference = base;
    if (axis == Axis::kHeight) {
      reference.p_WB.z() += s;
      reference.v_WB.z() = ds;
      reference.a_WB.z() = dds;
    } else {
      const Eigen::Vector3d axis_W = R_yaw * (axis == Axis::kRoll ? Eigen::Vector3d::UnitX()
                                                                 : Eigen::Vector3d::UnitY());
      reference.R_WB = Eigen::AngleAxisd(s, axis_W).toRotationMatrix() * base.R_WB;
      reference.w_WB = ds * axis_W;
      reference.dw_WB = dds * axis_W;
    }
    modes.SetTrackingReference(reference);
    rig.Cycle();
    // The state after the cycle against the reference of the cycle's end.
    const double t_end = t + 0.004;
    const double s_end = amplitude * std::sin(omega * t_end);
    const model::Vector3 rpy = testing::RollPitchYaw(R_yaw.transpose() * rig.truth().X_WB.linear());
    double error = 0.0;
    switch (axis) {
      case Axis::kRoll: error = rpy.x() - s_end; break;
      case Axis::kPitch: error = rpy.y() - s_end; break;
      case Axis::kHeight: error = rig.truth().X_WB.translation().z() - (z0_true + s_end); break;
    }
    sum_sq += error * error;
    ++n;
  }
  EXPECT_EQ(rig.truth().trunk_contacts, 0);
  return std::sqrt(sum_sq / n);
}

TEST(WbcTrackingTest, TracksARollSinusoid) {
  constexpr double kAmplitude = 0.15;  // rad
  const double rms = TrackSinusoid(Axis::kRoll, kAmplitude, 41);
  std::printf("roll sinusoid %.2f rad at 0.5 Hz: rms error %.4f rad (%.1f %% of amplitude)\n",
              kAmplitude, rms, 100.0 * rms / kAmplitude);
  EXPECT_LT(rms, 0.15 * kAmplitude);
}

TEST(WbcTrackingTest, TracksAPitchSinusoid) {
  constexpr double kAmplitude = 0.15;  // rad
  const double rms = TrackSinusoid(Axis::kPitch, kAmplitude, 42);
  std::printf("pitch sinusoid %.2f rad at 0.5 Hz: rms error %.4f rad (%.1f %% of amplitude)\n",
              kAmplitude, rms, 100.0 * rms / kAmplitude);
  EXPECT_LT(rms, 0.15 * kAmplitude);
}

TEST(WbcTrackingTest, TracksAHeightSinusoid) {
  constexpr double kAmplitude = 0.05;  // m
  const double rms = TrackSinusoid(Axis::kHeight, kAmplitude, 43);
  std::printf("height sinusoid %.3f m at 0.5 Hz: rms error %.4f m (%.1f %% of amplitude)\n",
              kAmplitude, rms, 100.0 * rms / kAmplitude);
  EXPECT_LT(rms, 0.15 * kAmplitude);
}

}  // namespace
}  // namespace surefoot::wbc
