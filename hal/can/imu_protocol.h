#pragma once
/// @file
/// Surefoot's IMU-on-CAN frames (hal/can/README.md has the table): each sample is three DLC-8 frames
/// on ids base, base + 1 and base + 2 (quaternion, gyro, accelerometer), each carrying the same 8-bit
/// sample counter, so that a sample is assembled only from frames of one measurement. The IMU sends
/// them unsolicited at its own rate. Pure and allocation-free, like the motor codec.

#include <array>
#include <cstdint>

#include "hal/can/can_frame.h"
#include "hal/can/mit_protocol.h"
#include "hal/hardware.h"

namespace surefoot::hal::can {

inline constexpr int kImuFrameCount = 3;
inline constexpr double kImuGyroLsb = 1e-3;   ///< rad/s per count: range +-32.767 rad/s
inline constexpr double kImuAccelLsb = 4e-3;  ///< m/s^2 per count: range +-131.068 m/s^2
/// Quaternion "smallest three": the three components other than the largest, each in
/// [-1/sqrt(2), 1/sqrt(2)], per count.
inline constexpr double kImuQuaternionLsb = 0.70710678118654752 / 32767.0;

/// One IMU measurement in the IMU frame (aligned with B): a value.
struct ImuSample {
  std::array<double, 4> quaternion_WB{1.0, 0.0, 0.0, 0.0};  ///< (w, x, y, z), any norm > 0
  std::array<double, 3> gyro_B{0.0, 0.0, 0.0};              ///< rad/s
  std::array<double, 3> accel_B{0.0, 0.0, 0.0};             ///< m/s^2, specific force
};

/// IMU side: the three frames of `sample` with sample counter `counter`. The quaternion is normalised
/// and sent with its largest component positive; rates and accelerations saturate to the frame's
/// range; NaN sends 0 (identity for a NaN quaternion).
std::array<CanFrame, kImuFrameCount> EncodeImuSample(const ImuSample& sample, std::uint8_t counter,
                                                     std::uint32_t base_id) noexcept;

/// Host side: assembles samples from the IMU's frames. A value (copyable); one per IMU.
class ImuAssembler {
 public:
  explicit ImuAssembler(std::uint32_t base_id = 0x100) : base_id_(base_id) {}

  /// True if `frame` is on one of the IMU's ids (base..base + 2, standard id).
  bool Owns(const CanFrame& frame) const noexcept {
    return !frame.extended && frame.id >= base_id_ && frame.id < base_id_ + kImuFrameCount;
  }
  /// Takes one frame the IMU owns. kOk if it was well formed; a malformed frame (length, reserved
  /// bits, a quaternion whose three components have a norm above 1) is dropped and its status returned.
  FrameStatus Feed(const CanFrame& frame) noexcept;
  /// If a new complete sample (three frames with one counter) arrived since the last call, writes it
  /// to `imu` (valid = true) and returns true; otherwise leaves `imu` alone.
  bool TakeSample(ImuState* imu) noexcept;

 private:
  struct Part {
    bool have = false;
    std::uint8_t counter = 0;
    std::array<double, 4> values{};
  };
  std::uint32_t base_id_;
  std::array<Part, kImuFrameCount> parts_{};
  bool ready_ = false;
  ImuState sample_{};
};

}  // namespace surefoot::hal::can
