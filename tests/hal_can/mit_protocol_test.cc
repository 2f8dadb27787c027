// The MIT motor codec: golden frames worked out by hand from the bit layout of
// docs/can-motor-protocol.md §1.2-1.5, round trips, saturation and refusals.

#include "hal/can/mit_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/hal_can/alloc_counter.h"
#include "tests/hal_can/test_config.h"

namespace surefoot::hal::can {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

const config::MotorModel kModel = testing::TestMotorModel();  // p +-12.5, v +-65, kp 0..500, kd 0..5, t +-18

CanFrame ReplyFrame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

TEST(FloatToUint, TruncatesLikeTheFirmware) {
  EXPECT_EQ(FloatToUint(0.0, -18.0, 18.0, 12), 2047u);    // 2047.5, the reference's figure
  EXPECT_EQ(FloatToUint(0.0, -12.5, 12.5, 16), 32767u);   // 32767.5
  EXPECT_EQ(FloatToUint(18.0, -18.0, 18.0, 12), 4095u);
  EXPECT_EQ(FloatToUint(-18.0, -18.0, 18.0, 12), 0u);
}

TEST(FloatToUint, SaturatesOutOfRangeAndNaN) {
  EXPECT_EQ(FloatToUint(1e9, -18.0, 18.0, 12), 4095u);
  EXPECT_EQ(FloatToUint(-1e9, -18.0, 18.0, 12), 0u);
  EXPECT_EQ(FloatToUint(std::nan(""), -18.0, 18.0, 12), 0u);
}

TEST(UintToFloat, DecodesTheReferencesWorkedFigures) {
  EXPECT_NEAR(UintToFloat(2047, -18.0, 18.0, 12), -0.0044, 5e-5);
  EXPECT_NEAR(UintToFloat(32767, -12.5, 12.5, 16), -0.00019, 5e-6);
}

TEST(EncodeCommand, ZeroCommandGoldenFrame) {
  const CanFrame f = EncodeCommand(3, MotorCommand{}, kModel);
  EXPECT_EQ(f.id, 3u);
  EXPECT_EQ(f.dlc, 8);
  // p 32767 = 7FFF, v 2047 = 7FF, kp 0, kd 0, t 2047 = 7FF
  EXPECT_EQ(f.data, (Bytes{0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}));
}

TEST(EncodeCommand, MixedCommandGoldenFrame) {
  // p 1.0 -> 13.5*65535/25 = 35388.9 -> 35388 = 8A3C; v -2 -> 63*4095/130 = 1984.5 -> 1984 = 7C0;
  // kp 20 -> 163.8 -> 163 = 0A3; kd 0.5 -> 409.5 -> 409 = 199; t 3 -> 21*4095/36 = 2388.75 -> 954
  const CanFrame f = EncodeCommand(1, MotorCommand{1.0, -2.0, 20.0, 0.5, 3.0}, kModel);
  EXPECT_EQ(f.data, (Bytes{0x8A, 0x3C, 0x7C, 0x00, 0xA3, 0x19, 0x99, 0x54}));
}

TEST(EncodeCommand, SaturatesEachFieldBeforePacking) {
  const CanFrame f = EncodeCommand(1, MotorCommand{100.0, -1000.0, 600.0, -1.0, 50.0}, kModel);
  // p FFFF, v 000, kp FFF, kd 000, t FFF
  EXPECT_EQ(f.data, (Bytes{0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0x00, 0x0F, 0xFF}));
}

TEST(EncodeCommand, NaNFieldSendsNoEffort) {
  const CanFrame f = EncodeCommand(1, MotorCommand{0.5, 0.0, 100.0, 1.0, std::nan("")}, kModel);
  EXPECT_EQ(f, EncodeCommand(1, MotorCommand{}, kModel));
}

TEST(EncodeCommand, NeverSpellsASpecialFrame) {
  // Every field at its maximum and t_int 4092 would read FF x7 FC: enter motor mode.
  const double t = -18.0 + 4092.2 * 36.0 / 4095.0;
  ASSERT_EQ(FloatToUint(t, -18.0, 18.0, 12), 4092u);
  const CanFrame f = EncodeCommand(1, MotorCommand{12.5, 65.0, 500.0, 5.0, t}, kModel);
  EXPECT_EQ(f.data, (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB}));
  EXPECT_EQ(DecodeCommand(f, kModel).special, SpecialCommand::kNone);
}

TEST(EncodeSpecial, EnterExitAndZeroFrames) {
  EXPECT_EQ(EncodeSpecial(2, SpecialCommand::kEnterMotorMode).data,
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}));
  EXPECT_EQ(EncodeSpecial(2, SpecialCommand::kExitMotorMode).data,
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD}));
  EXPECT_EQ(EncodeSpecial(2, SpecialCommand::kSetZero).data,
            (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE}));
  EXPECT_EQ(EncodeSpecial(2, SpecialCommand::kSetZero).id, 2u);
}

TEST(DecodeCommand, RecognisesSpecialFrames) {
  for (auto s : {SpecialCommand::kEnterMotorMode, SpecialCommand::kExitMotorMode, SpecialCommand::kSetZero}) {
    EXPECT_EQ(DecodeCommand(EncodeSpecial(5, s), kModel).special, s);
  }
}

TEST(DecodeCommand, RefusesShortFrames) {
  CanFrame f = EncodeCommand(1, MotorCommand{}, kModel);
  f.dlc = 7;
  EXPECT_EQ(DecodeCommand(f, kModel).status, FrameStatus::kWrongLength);
}

TEST(CommandRoundTrip, WithinOneQuantumBelowTheValue) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> p(kModel.p_min, kModel.p_max), v(kModel.v_min, kModel.v_max),
      kp(kModel.kp_min, kModel.kp_max), kd(kModel.kd_min, kModel.kd_max), t(kModel.t_min, kModel.t_max);
  const double qp = 25.0 / 65535.0, qv = 130.0 / 4095.0, qkp = 500.0 / 4095.0, qkd = 5.0 / 4095.0,
               qt = 36.0 / 4095.0;
  for (int i = 0; i < 10000; ++i) {
    const MotorCommand c{p(rng), v(rng), kp(rng), kd(rng), t(rng)};
    const CommandFrame d = DecodeCommand(EncodeCommand(1, c, kModel), kModel);
    ASSERT_EQ(d.status, FrameStatus::kOk);
    ASSERT_EQ(d.special, SpecialCommand::kNone);
    // Truncation: the decoded value is at most one quantum below, never above (plus rounding).
    EXPECT_LE(c.position - d.command.position, qp * 1.0000001);
    EXPECT_GE(c.position - d.command.position, -1e-9);
    EXPECT_NEAR(d.command.velocity, c.velocity, qv);
    EXPECT_NEAR(d.command.kp, c.kp, qkp);
    EXPECT_NEAR(d.command.kd, c.kd, qkd);
    EXPECT_NEAR(d.command.torque, c.torque, qt);
  }
}

TEST(DecodeReply, SixByteGoldenFrame) {
  // motor 2: p 7FFF, v 7FF, t 7FF (the encoding of zeros)
  const MotorReply r = DecodeReply(ReplyFrame(0, {0x02, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF}), 0, kModel);
  ASSERT_EQ(r.status, FrameStatus::kOk);
  EXPECT_EQ(r.motor_id, 2);
  EXPECT_NEAR(r.position, -0.00019, 5e-6);
  EXPECT_NEAR(r.velocity, 2047.0 * 130.0 / 4095.0 - 65.0, 1e-12);
  EXPECT_NEAR(r.torque, -0.0044, 5e-5);
  EXPECT_TRUE(std::isnan(r.voltage));
  EXPECT_TRUE(std::isnan(r.temperature));
}

TEST(DecodeReply, SevenByteFrameCarriesTheBusVoltage) {
  const MotorReply r = DecodeReply(ReplyFrame(0, {0x01, 0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0x80}), 0, kModel);
  ASSERT_EQ(r.status, FrameStatus::kOk);
  EXPECT_DOUBLE_EQ(r.position, 12.5);
  EXPECT_DOUBLE_EQ(r.velocity, -65.0);
  EXPECT_DOUBLE_EQ(r.torque, 18.0);
  EXPECT_NEAR(r.voltage, 128.0 * 40.0 / 255.0, 1e-12);
  EXPECT_TRUE(std::isnan(r.temperature));
}

TEST(DecodeReply, EightByteFrameCarriesTemperatureAndError) {
  const MotorReply r =
      DecodeReply(ReplyFrame(0, {0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x2D, 0x01}), 0, kModel);
  ASSERT_EQ(r.status, FrameStatus::kOk);
  EXPECT_DOUBLE_EQ(r.position, -12.5);
  EXPECT_DOUBLE_EQ(r.temperature, 45.0);
  EXPECT_EQ(r.error_code, 1);
  EXPECT_EQ(r.faults, kOverTemperature);
  EXPECT_TRUE(std::isnan(r.voltage));
}

TEST(DecodeReply, RefusesWrongLengthWithNaNValues) {
  const MotorReply r = DecodeReply(ReplyFrame(0, {0x02, 0x7F, 0xFF, 0x7F, 0xF7}), 0, kModel);
  EXPECT_EQ(r.status, FrameStatus::kWrongLength);
  EXPECT_TRUE(std::isnan(r.position));
  EXPECT_TRUE(std::isnan(r.velocity));
  EXPECT_TRUE(std::isnan(r.torque));
}

TEST(DecodeReply, RefusesAnotherHostsId) {
  EXPECT_EQ(DecodeReply(ReplyFrame(5, {0x02, 0, 0, 0, 0, 0}), 0, kModel).status, FrameStatus::kUnexpectedId);
}

TEST(DecodeReply, RefusesRemoteAndExtendedFrames) {
  CanFrame f = ReplyFrame(0, {0x02, 0, 0, 0, 0, 0});
  f.remote = true;
  EXPECT_EQ(DecodeReply(f, 0, kModel).status, FrameStatus::kNotData);
  f.remote = false;
  f.extended = true;
  EXPECT_EQ(DecodeReply(f, 0, kModel).status, FrameStatus::kNotData);
}

TEST(ReplyRoundTrip, AllFormatsWithinOneQuantum) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> p(-12.5, 12.5), v(-65, 65), t(-18, 18), volt(0, 40), temp(0, 255);
  for (auto format : {ReplyFormat::kBasic, ReplyFormat::kVoltage, ReplyFormat::kTemperatureError}) {
    for (int i = 0; i < 2000; ++i) {
      MotorReply in;
      in.position = p(rng);
      in.velocity = v(rng);
      in.torque = t(rng);
      in.voltage = volt(rng);
      in.temperature = temp(rng);
      in.error_code = 0;
      const MotorReply out = DecodeReply(EncodeReply(9, 0x10, in, kModel, format), 0x10, kModel);
      ASSERT_EQ(out.status, FrameStatus::kOk);
      EXPECT_EQ(out.motor_id, 9);
      EXPECT_NEAR(out.position, in.position, 25.0 / 65535.0);
      EXPECT_NEAR(out.velocity, in.velocity, 130.0 / 4095.0);
      EXPECT_NEAR(out.torque, in.torque, 36.0 / 4095.0);
      EXPECT_EQ(std::isnan(out.voltage), format != ReplyFormat::kVoltage);
      EXPECT_EQ(std::isnan(out.temperature), format != ReplyFormat::kTemperatureError);
      if (format == ReplyFormat::kVoltage) {
        EXPECT_NEAR(out.voltage, in.voltage, 40.0 / 255.0);
      }
      if (format == ReplyFormat::kTemperatureError) {
        EXPECT_NEAR(out.temperature, in.temperature, 0.5);
      }
    }
  }
}

TEST(FaultsOfErrorCode, MapsTheCubeMarsCodes) {
  EXPECT_EQ(FaultsOfErrorCode(0), kJointOk);
  EXPECT_EQ(FaultsOfErrorCode(2), kOverCurrent);
  EXPECT_EQ(FaultsOfErrorCode(3), kOverVoltage);
  EXPECT_EQ(FaultsOfErrorCode(4), kUnderVoltage);
  EXPECT_EQ(FaultsOfErrorCode(5), kEncoderFault);
  EXPECT_EQ(FaultsOfErrorCode(6), kOverCurrent);
  EXPECT_EQ(FaultsOfErrorCode(77), kOutOfRange);
}

TEST(CheckMotorModel, AcceptsTheReferenceRanges) { EXPECT_EQ(CheckMotorModel(kModel, "motor_models[0]"), ""); }

TEST(CheckMotorModel, NamesTheFieldAndValue) {
  config::MotorModel m = kModel;
  m.t_min = 5.0;
  m.t_max = 5.0;
  EXPECT_EQ(CheckMotorModel(m, "motor_models[1]"),
            "motor_models[1] ('test_mit'): t_min = 5, t_max = 5 N m: need finite values with t_min < t_max");
}

TEST(CheckMotorModel, RefusesANonPositiveGearRatio) {
  config::MotorModel m = kModel;
  m.gear_ratio = 0.0;
  EXPECT_NE(CheckMotorModel(m, "motor_models[0]").find("gear_ratio = 0: allowed: a finite value > 0"),
            std::string::npos);
}

TEST(Codec, EncodeAndDecodeAllocateNothing) {
  const std::size_t before = surefoot::testing::AllocationCount();
  double sink = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const CanFrame c = EncodeCommand(1, MotorCommand{0.001 * i, 1.0, 10.0, 0.1, 0.5}, kModel);
    sink += DecodeCommand(c, kModel).command.position;
    sink += DecodeReply(EncodeReply(1, 0, MotorReply{}, kModel, ReplyFormat::kTemperatureError), 0, kModel).torque;
  }
  EXPECT_EQ(surefoot::testing::AllocationCount(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace surefoot::hal::can
