#pragma once
/// @file
/// The MIT Mini Cheetah motor CAN protocol (docs/can-motor-protocol.md §1): pure,
/// allocation-free, non-throwing functions over fixed-size frames, for the host (encode commands,
/// decode replies) and for a motor emulator (decode commands, encode replies).
///
/// Command (host -> motor, id = motor id, DLC 8): position 16 bit, velocity 12, kp 12, kd 12,
/// feed-forward torque 12, big-endian, packed without gaps. Reply (motor -> host, id = host id, DLC 6,
/// 7 or 8): byte 0 motor id, position 16 bit, velocity 12, torque 12; byte 6 is the bus voltage
/// (7-byte bgkatz firmware) or the temperature (8-byte CubeMars firmware, byte 7 its error code).
/// Values are quantised over each motor model's ranges (config::MotorModel): the host saturates before
/// packing, because the firmware does not clamp, and truncates as the firmware does.

#include <cstdint>
#include <string>

#include "config/robot_config.h"
#include "hal/can/can_frame.h"
#include "hal/hardware.h"

namespace surefoot::hal::can {

inline constexpr int kPositionBits = 16;
inline constexpr int kVelocityBits = 12;
inline constexpr int kGainBits = 12;
inline constexpr int kTorqueBits = 12;
inline constexpr int kVoltageBits = 8;
inline constexpr double kVoltageMax = 40.0;  ///< V, full scale of the 7-byte reply's byte 6

/// Saturates x to [x_min, x_max], then maps it to an unsigned `bits`-bit integer the way the firmware
/// does (truncation): 0.0 on [-18, 18] with 12 bits is 2047. NaN maps to the integer of x_min.
/// Precondition: x_min < x_max, 1 <= bits <= 16.
std::uint32_t FloatToUint(double x, double x_min, double x_max, int bits) noexcept;
/// The inverse map: x_int * (x_max - x_min) / (2^bits - 1) + x_min, always within [x_min, x_max].
double UintToFloat(std::uint32_t x_int, double x_min, double x_max, int bits) noexcept;

/// The five fields of a command, motor side (after direction, zero offset and gear ratio), SI units:
/// rad, rad/s, N m/rad, N m s/rad, N m. A value, like every struct here.
struct MotorCommand {
  double position = 0.0;
  double velocity = 0.0;
  double kp = 0.0;
  double kd = 0.0;
  double torque = 0.0;
};

/// The special frames (data FF FF FF FF FF FF FF Fx) the firmware treats as mode changes.
enum class SpecialCommand : std::uint8_t {
  kNone = 0,
  kEnterMotorMode,  ///< FF x7 FC
  kExitMotorMode,   ///< FF x7 FD
  kSetZero,         ///< FF x7 FE: the present position becomes zero
};

/// Why a frame was not accepted. Expected on a real bus; never an exception.
enum class FrameStatus : std::uint8_t {
  kOk = 0,
  kWrongLength,   ///< DLC not one the frame type allows
  kUnexpectedId,  ///< CAN id not the one the frame type is sent on
  kNotData,       ///< remote or extended-id frame
  kBadValue,      ///< a field outside what the format allows (e.g. reserved bits set)
};

const char* ToString(FrameStatus status) noexcept;

/// Command frame to `motor_id` (11-bit). Each field is saturated to the model's range before packing.
/// A command with a NaN field is sent as no effort (kp = kd = torque = 0, position and velocity 0),
/// and a command whose bytes would spell a special frame has its torque lowered by at most 3 quanta
/// so that it cannot change the motor's mode.
CanFrame EncodeCommand(std::uint32_t motor_id, const MotorCommand& command,
                       const config::MotorModel& model) noexcept;
/// The enter-motor-mode, exit-motor-mode or set-zero frame to `motor_id`. Precondition: not kNone.
CanFrame EncodeSpecial(std::uint32_t motor_id, SpecialCommand special) noexcept;

/// A command frame as a motor reads it.
struct CommandFrame {
  FrameStatus status = FrameStatus::kOk;
  SpecialCommand special = SpecialCommand::kNone;  ///< if not kNone, `command` is not meaningful
  MotorCommand command;
};
/// Motor side: decodes a frame sent to a motor (DLC 8, standard id; the id is the caller's to check).
CommandFrame DecodeCommand(const CanFrame& frame, const config::MotorModel& model) noexcept;

/// Which reply the motor firmware sends (by its DLC).
enum class ReplyFormat : std::uint8_t {
  kBasic = 6,              ///< original Mini Cheetah: position, velocity, torque
  kVoltage = 7,            ///< bgkatz firmware: + bus voltage (8 bit, 0..40 V)
  kTemperatureError = 8,   ///< CubeMars: + temperature (deg C, 0..255) and error code
};

/// A decoded reply. Values the frame does not carry, and all values of a refused frame, are NaN.
struct MotorReply {
  FrameStatus status = FrameStatus::kOk;
  std::uint8_t motor_id = 0;  ///< byte 0
  double position = kNaN;     ///< rad, within the model's [p_min, p_max]
  double velocity = kNaN;     ///< rad/s, within [v_min, v_max]
  double torque = kNaN;       ///< N m, within [t_min, t_max]
  double voltage = kNaN;      ///< V, 7-byte replies only, within [0, 40]
  double temperature = kNaN;  ///< deg C, 8-byte replies only, within [0, 255]
  std::uint8_t error_code = 0;      ///< 8-byte replies only: 0 none, 1..6 as in the reference
  std::uint32_t faults = kJointOk;  ///< JointFault flags for error_code
};

/// The integer fields of a reply, before scaling: lets the host find the motor (and so its model)
/// from byte 0 before it scales the values.
struct RawReply {
  FrameStatus status = FrameStatus::kOk;
  std::uint8_t motor_id = 0;
  std::uint8_t dlc = 0;
  std::uint16_t position = 0;  ///< 16 bit
  std::uint16_t velocity = 0;  ///< 12 bit
  std::uint16_t torque = 0;    ///< 12 bit
  std::uint8_t byte6 = 0;
  std::uint8_t byte7 = 0;
};

/// Checks a reply frame: standard data frame on `host_id`, DLC 6, 7 or 8.
RawReply DecodeReplyRaw(const CanFrame& frame, std::uint32_t host_id) noexcept;
/// Scales the fields of `raw` over `model`'s ranges.
MotorReply ScaleReply(const RawReply& raw, const config::MotorModel& model) noexcept;
/// DecodeReplyRaw then ScaleReply.
MotorReply DecodeReply(const CanFrame& frame, std::uint32_t host_id,
                       const config::MotorModel& model) noexcept;

/// Motor side: the reply of `motor_id` to `host_id` in `format`, values saturated to the model's
/// ranges (voltage to [0, 40] V, temperature to [0, 255] deg C; NaN sends the range's minimum).
CanFrame EncodeReply(std::uint8_t motor_id, std::uint32_t host_id, const MotorReply& values,
                     const config::MotorModel& model, ReplyFormat format) noexcept;

/// JointFault flags of a CubeMars error code (1 over-temperature, 2 over-current, 3 over-voltage,
/// 4 under-voltage, 5 encoder fault, 6 phase-current unbalance -> kOverCurrent; other codes
/// -> kOutOfRange).
std::uint32_t FaultsOfErrorCode(std::uint8_t error_code) noexcept;

/// Non-real-time: "" if the model's ranges are usable (finite, min < max, kp_min and kd_min >= 0,
/// gear_ratio > 0), else what is wrong, naming `where` (e.g. "motor_models[1]"), the field, the value
/// and the allowed range.
std::string CheckMotorModel(const config::MotorModel& model, const std::string& where);

}  // namespace surefoot::hal::can
