#include "hal/can/mit_protocol.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace surefoot::hal::can {
namespace {

std::uint32_t MaxInt(int bits) { return (1u << bits) - 1u; }

std::uint8_t Byte(std::uint32_t value) { return static_cast<std::uint8_t>(value & 0xFFu); }

bool IsStandardData(const CanFrame& frame) {
  return !frame.extended && !frame.remote && frame.id <= kStandardIdMask;
}

SpecialCommand SpecialOf(const CanFrame& frame) {
  for (int i = 0; i < 7; ++i) {
    if (frame.data[i] != 0xFF) return SpecialCommand::kNone;
  }
  switch (frame.data[7]) {
    case 0xFC: return SpecialCommand::kEnterMotorMode;
    case 0xFD: return SpecialCommand::kExitMotorMode;
    case 0xFE: return SpecialCommand::kSetZero;
    default: return SpecialCommand::kNone;
  }
}

double Saturate(double x, double lo, double hi) {
  if (std::isnan(x)) return lo;
  return std::min(std::max(x, lo), hi);
}

}  // namespace

std::uint32_t FloatToUint(double x, double x_min, double x_max, int bits) noexcept {
  const double span = x_max - x_min;
  const double scaled = (Saturate(x, x_min, x_max) - x_min) * static_cast<double>(MaxInt(bits)) / span;
  // Rounding can push the product of the maximum one ulp past 2^bits - 1.
  return std::min(static_cast<std::uint32_t>(scaled), MaxInt(bits));
}

double UintToFloat(std::uint32_t x_int, double x_min, double x_max, int bits) noexcept {
  const double span = x_max - x_min;
  const double x = static_cast<double>(x_int) * span / static_cast<double>(MaxInt(bits)) + x_min;
  return std::min(std::max(x, x_min), x_max);
}

const char* ToString(FrameStatus status) noexcept {
  switch (status) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kWrongLength: return "wrong length";
    case FrameStatus::kUnexpectedId: return "unexpected id";
    case FrameStatus::kNotData: return "not a standard data frame";
    case FrameStatus::kBadValue: return "bad value";
  }
  return "unknown";
}

CanFrame EncodeCommand(std::uint32_t motor_id, const MotorCommand& command,
                       const config::MotorModel& model) noexcept {
  MotorCommand c = command;
  if (std::isnan(c.position) || std::isnan(c.velocity) || std::isnan(c.kp) || std::isnan(c.kd) ||
      std::isnan(c.torque)) {
    c = MotorCommand{};
  }
  const std::uint32_t p = FloatToUint(c.position, model.p_min, model.p_max, kPositionBits);
  const std::uint32_t v = FloatToUint(c.velocity, model.v_min, model.v_max, kVelocityBits);
  const std::uint32_t kp = FloatToUint(c.kp, model.kp_min, model.kp_max, kGainBits);
  const std::uint32_t kd = FloatToUint(c.kd, model.kd_min, model.kd_max, kGainBits);
  std::uint32_t t = FloatToUint(c.torque, model.t_min, model.t_max, kTorqueBits);
  if (p == 0xFFFF && v == 0xFFF && kp == 0xFFF && kd == 0xFFF && t >= 0xFFC && t <= 0xFFE) {
    t = 0xFFB;  // FF..FC/FD/FE would enter, exit or re-zero the motor
  }
  CanFrame frame;
  frame.id = motor_id & kStandardIdMask;
  frame.dlc = 8;
  frame.data[0] = Byte(p >> 8);
  frame.data[1] = Byte(p);
  frame.data[2] = Byte(v >> 4);
  frame.data[3] = Byte(((v & 0xFu) << 4) | (kp >> 8));
  frame.data[4] = Byte(kp);
  frame.data[5] = Byte(kd >> 4);
  frame.data[6] = Byte(((kd & 0xFu) << 4) | (t >> 8));
  frame.data[7] = Byte(t);
  return frame;
}

CanFrame EncodeSpecial(std::uint32_t motor_id, SpecialCommand special) noexcept {
  CanFrame frame;
  frame.id = motor_id & kStandardIdMask;
  frame.dlc = 8;
  frame.data.fill(0xFF);
  switch (special) {
    case SpecialCommand::kEnterMotorMode: frame.data[7] = 0xFC; break;
    case SpecialCommand::kExitMotorMode: frame.data[7] = 0xFD; break;
    case SpecialCommand::kSetZero: frame.data[7] = 0xFE; break;
    case SpecialCommand::kNone: std::abort();  // programmer error: not a special frame
  }
  return frame;
}

CommandFrame DecodeCommand(const CanFrame& frame, const config::MotorModel& model) noexcept {
  CommandFrame out;
  if (!IsStandardData(frame)) {
    out.status = FrameStatus::kNotData;
    return out;
  }
  if (frame.dlc != 8) {
    out.status = FrameStatus::kWrongLength;
    return out;
  }
  out.special = SpecialOf(frame);
  if (out.special != SpecialCommand::kNone) return out;
  const auto& d = frame.data;
  const std::uint32_t p = (std::uint32_t{d[0]} << 8) | d[1];
  const std::uint32_t v = (std::uint32_t{d[2]} << 4) | (d[3] >> 4);
  const std::uint32_t kp = ((std::uint32_t{d[3]} & 0xFu) << 8) | d[4];
  const std::uint32_t kd = (std::uint32_t{d[5]} << 4) | (d[6] >> 4);
  const std::uint32_t t = ((std::uint32_t{d[6]} & 0xFu) << 8) | d[7];
  out.command.position = UintToFloat(p, model.p_min, model.p_max, kPositionBits);
  out.command.velocity = UintToFloat(v, model.v_min, model.v_max, kVelocityBits);
  out.command.kp = UintToFloat(kp, model.kp_min, model.kp_max, kGainBits);
  out.command.kd = UintToFloat(kd, model.kd_min, model.kd_max, kGainBits);
  out.command.torque = UintToFloat(t, model.t_min, model.t_max, kTorqueBits);
  return out;
}

RawReply DecodeReplyRaw(const CanFrame& frame, std::uint32_t host_id) noexcept {
  RawReply raw;
  raw.dlc = frame.dlc;
  if (!IsStandardData(frame)) {
    raw.status = FrameStatus::kNotData;
  } else if (frame.id != host_id) {
    raw.status = FrameStatus::kUnexpectedId;
  } else if (frame.dlc < 6 || frame.dlc > 8) {
    raw.status = FrameStatus::kWrongLength;
  }
  if (raw.status != FrameStatus::kOk) return raw;
  const auto& d = frame.data;
  raw.motor_id = d[0];
  raw.position = static_cast<std::uint16_t>((d[1] << 8) | d[2]);
  raw.velocity = static_cast<std::uint16_t>((d[3] << 4) | (d[4] >> 4));
  raw.torque = static_cast<std::uint16_t>(((d[4] & 0xF) << 8) | d[5]);
  if (frame.dlc >= 7) raw.byte6 = d[6];
  if (frame.dlc == 8) raw.byte7 = d[7];
  return raw;
}

MotorReply ScaleReply(const RawReply& raw, const config::MotorModel& model) noexcept {
  MotorReply out;
  out.status = raw.status;
  if (raw.status != FrameStatus::kOk) return out;
  out.motor_id = raw.motor_id;
  out.position = UintToFloat(raw.position, model.p_min, model.p_max, kPositionBits);
  out.velocity = UintToFloat(raw.velocity, model.v_min, model.v_max, kVelocityBits);
  out.torque = UintToFloat(raw.torque, model.t_min, model.t_max, kTorqueBits);
  if (raw.dlc == 7) {
    out.voltage = UintToFloat(raw.byte6, 0.0, kVoltageMax, kVoltageBits);
  } else if (raw.dlc == 8) {
    out.temperature = raw.byte6;
    out.error_code = raw.byte7;
    out.faults = FaultsOfErrorCode(raw.byte7);
  }
  return out;
}

MotorReply DecodeReply(const CanFrame& frame, std::uint32_t host_id,
                       const config::MotorModel& model) noexcept {
  return ScaleReply(DecodeReplyRaw(frame, host_id), model);
}

CanFrame EncodeReply(std::uint8_t motor_id, std::uint32_t host_id, const MotorReply& values,
                     const config::MotorModel& model, ReplyFormat format) noexcept {
  const std::uint32_t p = FloatToUint(values.position, model.p_min, model.p_max, kPositionBits);
  const std::uint32_t v = FloatToUint(values.velocity, model.v_min, model.v_max, kVelocityBits);
  const std::uint32_t t = FloatToUint(values.torque, model.t_min, model.t_max, kTorqueBits);
  CanFrame frame;
  frame.id = host_id & kStandardIdMask;
  frame.dlc = static_cast<std::uint8_t>(format);
  frame.data[0] = motor_id;
  frame.data[1] = Byte(p >> 8);
  frame.data[2] = Byte(p);
  frame.data[3] = Byte(v >> 4);
  frame.data[4] = Byte(((v & 0xFu) << 4) | (t >> 8));
  frame.data[5] = Byte(t);
  if (format == ReplyFormat::kVoltage) {
    frame.data[6] = Byte(FloatToUint(values.voltage, 0.0, kVoltageMax, kVoltageBits));
  } else if (format == ReplyFormat::kTemperatureError) {
    frame.data[6] = Byte(static_cast<std::uint32_t>(std::lround(Saturate(values.temperature, 0.0, 255.0))));
    frame.data[7] = values.error_code;
  }
  return frame;
}

std::uint32_t FaultsOfErrorCode(std::uint8_t error_code) noexcept {
  switch (error_code) {
    case 0: return kJointOk;
    case 1: return kOverTemperature;
    case 2: return kOverCurrent;
    case 3: return kOverVoltage;
    case 4: return kUnderVoltage;
    case 5: return kEncoderFault;
    case 6: return kOverCurrent;  // phase-current unbalance
    default: return kOutOfRange;
  }
}

std::string CheckMotorModel(const config::MotorModel& model, const std::string& where) {
  std::ostringstream problems;
  const auto range = [&](const char* name, double lo, double hi, const char* unit) {
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
      problems << where << " ('" << model.name << "'): " << name << "_min = " << lo << ", " << name
               << "_max = " << hi << " " << unit << ": need finite values with " << name << "_min < "
               << name << "_max\n";
    }
  };
  range("p", model.p_min, model.p_max, "rad");
  range("v", model.v_min, model.v_max, "rad/s");
  range("kp", model.kp_min, model.kp_max, "N m/rad");
  range("kd", model.kd_min, model.kd_max, "N m s/rad");
  range("t", model.t_min, model.t_max, "N m");
  if (model.kp_min < 0.0) {
    problems << where << " ('" << model.name << "'): kp_min = " << model.kp_min
             << " N m/rad: a gain cannot be negative (allowed: >= 0)\n";
  }
  if (model.kd_min < 0.0) {
    problems << where << " ('" << model.name << "'): kd_min = " << model.kd_min
             << " N m s/rad: a gain cannot be negative (allowed: >= 0)\n";
  }
  if (!std::isfinite(model.gear_ratio) || !(model.gear_ratio > 0.0)) {
    problems << where << " ('" << model.name << "'): gear_ratio = " << model.gear_ratio
             << ": allowed: a finite value > 0\n";
  }
  std::string text = problems.str();
  if (!text.empty()) text.pop_back();
  return text;
}

}  // namespace surefoot::hal::can
