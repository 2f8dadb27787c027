#include "sim/telemetry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <system_error>

namespace surefoot::sim {
namespace {

// Significant digits of a value (1 um in metres, 1e-4 N m at 10 N m); time gets microseconds.
constexpr int kDigits = 6;
constexpr int kTimeDecimals = 6;

}  // namespace

std::vector<std::string> TelemetryColumns() {
  std::vector<std::string> names = {"time",       "base_x",   "base_y",  "base_z",  "base_roll",
                                    "base_pitch", "base_yaw", "base_qw", "base_qx", "base_qy",
                                    "base_qz",    "base_vx",  "base_vy", "base_vz", "base_wx",
                                    "base_wy",    "base_wz"};
  const char* per_joint[] = {"q", "q_meas", "qd", "qd_meas", "tau", "q_cmd"};
  for (const char* prefix : per_joint) {
    for (int j = 0; j < model::kNumJoints; ++j) {
      names.push_back(std::string(prefix) + "_" + std::string(model::JointName(j)));
    }
  }
  const char* per_foot[] = {"fx", "fy", "fz", "px", "py", "pz"};
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    for (const char* suffix : per_foot) {
      names.push_back("foot_" + std::string(model::LegName(leg)) + "_" + suffix);
    }
  }
  names.insert(names.end(),
               {"imu_gyro_x", "imu_gyro_y", "imu_gyro_z", "imu_accel_x", "imu_accel_y",
                "imu_accel_z", "tilted_planks", "broken_blocks", "max_plank_tilt_deg"});
  return names;
}

TelemetryWriter::TelemetryWriter(const std::filesystem::path& path,
                                 const std::vector<std::string>& controller_columns)
    : path_(path), controller_columns_(static_cast<int>(controller_columns.size())) {
  out_.open(path_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) throw std::runtime_error("telemetry: cannot write " + path_.string());
  std::vector<std::string> names = TelemetryColumns();
  names.insert(names.end(), controller_columns.begin(), controller_columns.end());
  columns_ = static_cast<int>(names.size());
  std::string header;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) header += ',';
    header += names[i];
  }
  header += '\n';
  out_ << header;
  line_.reserve(static_cast<std::size_t>(columns_) * 16);
}

void TelemetryWriter::Put(double value) {
  if (!line_.empty()) line_ += ',';
  if (!std::isfinite(value)) {
    line_ += "nan";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value,
                                    std::chars_format::general, kDigits);
  line_.append(buffer, result.ptr);
}

void TelemetryWriter::PutTime(double time_s) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), time_s,
                                    std::chars_format::fixed, kTimeDecimals);
  line_.append(buffer, result.ptr);
}

void TelemetryWriter::Write(const TelemetryFrame& frame) {
  const RobotTruth& truth = *frame.truth;
  const hal::RobotState& measured = *frame.measured;
  const model::Matrix3& R = truth.X_WB.linear();
  const Eigen::Quaterniond quat(R);
  line_.clear();
  PutTime(frame.time_s);
  for (int i = 0; i < 3; ++i) Put(truth.X_WB.translation()[i]);
  Put(std::atan2(R(2, 1), R(2, 2)));
  Put(std::asin(std::clamp(-R(2, 0), -1.0, 1.0)));
  Put(std::atan2(R(1, 0), R(0, 0)));
  Put(quat.w());
  Put(quat.x());
  Put(quat.y());
  Put(quat.z());
  for (int i = 0; i < 3; ++i) Put(truth.v_WB[i]);
  for (int i = 0; i < 3; ++i) Put(truth.w_WB[i]);
  for (int j = 0; j < model::kNumJoints; ++j) Put(truth.q[j]);
  for (const hal::JointState& joint : measured.joints) Put(joint.position);
  for (int j = 0; j < model::kNumJoints; ++j) Put(truth.qd[j]);
  for (const hal::JointState& joint : measured.joints) Put(joint.velocity);
  for (int j = 0; j < model::kNumJoints; ++j) Put((*frame.motor_torque)[j]);
  for (const hal::JointCommand& joint : frame.command->joints) Put(joint.position);
  for (int leg = 0; leg < model::kNumLegs; ++leg) {
    const auto k = static_cast<std::size_t>(leg);
    for (int i = 0; i < 3; ++i) Put(truth.f_WF[k][i]);
    for (int i = 0; i < 3; ++i) Put(truth.p_WF[k][i]);
  }
  for (double w : measured.imu.gyro_B) Put(w);
  for (double a : measured.imu.accel_B) Put(a);
  Put(frame.tilted_planks);
  Put(frame.broken_blocks);
  Put(frame.max_plank_tilt_rad * 180.0 / std::numbers::pi);
  for (int i = 0; i < controller_columns_; ++i) {
    Put(frame.controller_values != nullptr ? frame.controller_values[i] : std::nan(""));
  }
  line_ += '\n';
  out_ << line_;
  ++rows_;
}

void TelemetryWriter::Flush() {
  out_.flush();
  if (!out_) throw std::runtime_error("telemetry: writing " + path_.string() + " failed");
}

}  // namespace surefoot::sim
