#include "hal/can/imu_protocol.h"

#include <algorithm>
#include <cmath>

namespace surefoot::hal::can {
namespace {

// Rounding of three components at the edge of their range can lift the sum of squares a little above 1.
constexpr double kNormTolerance = 1e-3;

std::int16_t ToCount(double x, double lsb) {
  if (std::isnan(x)) return 0;
  const double counts = std::round(x / lsb);
  return static_cast<std::int16_t>(std::clamp(counts, -32767.0, 32767.0));
}

double FromCount(const std::array<std::uint8_t, 8>& d, int i, double lsb) {
  const auto value = static_cast<std::int16_t>(static_cast<std::uint16_t>((d[2 * i] << 8) | d[2 * i + 1]));
  return value * lsb;
}

void PutCount(std::array<std::uint8_t, 8>& d, int i, std::int16_t value) {
  const auto bits = static_cast<std::uint16_t>(value);
  d[2 * i] = static_cast<std::uint8_t>(bits >> 8);
  d[2 * i + 1] = static_cast<std::uint8_t>(bits & 0xFF);
}

}  // namespace

std::array<CanFrame, kImuFrameCount> EncodeImuSample(const ImuSample& sample, std::uint8_t counter,
                                                     std::uint32_t base_id) noexcept {
  std::array<CanFrame, kImuFrameCount> frames{};
  for (int k = 0; k < kImuFrameCount; ++k) {
    frames[k].id = (base_id + static_cast<std::uint32_t>(k)) & kStandardIdMask;
    frames[k].dlc = 8;
    frames[k].data[6] = counter;
  }
  std::array<double, 4> q = sample.quaternion_WB;
  double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    q = {1.0, 0.0, 0.0, 0.0};
    norm = 1.0;
  }
  int largest = 0;
  for (int i = 1; i < 4; ++i) {
    if (std::abs(q[i]) > std::abs(q[largest])) largest = i;
  }
  const double sign = q[largest] < 0.0 ? -1.0 : 1.0;  // q and -q are one rotation
  int slot = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == largest) continue;
    PutCount(frames[0].data, slot++, ToCount(sign * q[i] / norm, kImuQuaternionLsb));
  }
  frames[0].data[7] = static_cast<std::uint8_t>(largest);
  for (int i = 0; i < 3; ++i) {
    PutCount(frames[1].data, i, ToCount(sample.gyro_B[i], kImuGyroLsb));
    PutCount(frames[2].data, i, ToCount(sample.accel_B[i], kImuAccelLsb));
  }
  return frames;
}

FrameStatus ImuAssembler::Feed(const CanFrame& frame) noexcept {
  if (frame.remote || frame.extended) return FrameStatus::kNotData;
  if (!Owns(frame)) return FrameStatus::kUnexpectedId;
  if (frame.dlc != 8) return FrameStatus::kWrongLength;
  const int k = static_cast<int>(frame.id - base_id_);
  const auto& d = frame.data;
  Part part;
  part.have = true;
  part.counter = d[6];
  if (k == 0) {
    if ((d[7] & 0xFC) != 0) return FrameStatus::kBadValue;
    const int largest = d[7] & 0x3;
    double sum = 0.0;
    int slot = 0;
    for (int i = 0; i < 4; ++i) {
      if (i == largest) continue;
      part.values[i] = FromCount(d, slot++, kImuQuaternionLsb);
      sum += part.values[i] * part.values[i];
    }
    if (sum > 1.0 + kNormTolerance) return FrameStatus::kBadValue;
    part.values[largest] = std::sqrt(std::max(0.0, 1.0 - sum));
    const double norm = std::sqrt(std::max(sum, 0.0) + part.values[largest] * part.values[largest]);
    for (double& c : part.values) c = std::clamp(c / norm, -1.0, 1.0);
  } else {
    if (d[7] != 0) return FrameStatus::kBadValue;
    const double lsb = k == 1 ? kImuGyroLsb : kImuAccelLsb;
    for (int i = 0; i < 3; ++i) part.values[i] = FromCount(d, i, lsb);
  }
  parts_[k] = part;
  if (parts_[0].have && parts_[1].have && parts_[2].have && parts_[0].counter == parts_[1].counter &&
      parts_[1].counter == parts_[2].counter) {
    for (int i = 0; i < 4; ++i) sample_.quaternion_WB[i] = parts_[0].values[i];
    for (int i = 0; i < 3; ++i) {
      sample_.gyro_B[i] = parts_[1].values[i];
      sample_.accel_B[i] = parts_[2].values[i];
    }
    sample_.valid = true;
    ready_ = true;
    for (Part& p : parts_) p.have = false;
  }
  return FrameStatus::kOk;
}

bool ImuAssembler::TakeSample(ImuState* imu) noexcept {
  if (!ready_) return false;
  *imu = sample_;
  ready_ = false;
  return true;
}

}  // namespace surefoot::hal::can
