#pragma once
/// @file
/// The run's telemetry as CSV: one header line of column names, then one line per recorded
/// control cycle, time (s) in the first column, numbers only, '.' as the decimal point (written
/// with std::to_chars, independent of the locale), so that PlotJuggler's CSV loader reads it and
/// two runs with the same seed write the same bytes.

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hal/hardware.h"
#include "model/robot_model.h"
#include "sim/ground_truth.h"

namespace surefoot::sim {

/// What one telemetry row shows: a value that points at the run's current state.
struct TelemetryFrame {
  double time_s = 0.0;
  const RobotTruth* truth = nullptr;              ///< ground truth
  const hal::RobotState* measured = nullptr;      ///< what the controller read
  const hal::RobotCommand* command = nullptr;     ///< what it wrote
  const model::Vector12* motor_torque = nullptr;  ///< N m, executed by the motors
  int tilted_planks = 0;                          ///< terrain truth, counts so far
  int broken_blocks = 0;
  double max_plank_tilt_rad = 0.0;
  /// The controller's own columns (Controller::CalcTelemetry), as many as the writer was given
  /// extra column names; null when it has none.
  const double* controller_values = nullptr;
};

/// The column names, in order: time, base pose (x y z in W, roll pitch yaw, quaternion), base
/// twist (linear and angular, in W), per joint true and measured angle, rate, motor torque and
/// commanded angle, per foot contact force (W) and position (W), the IMU's gyro and
/// accelerometer (B), terrain counts.
std::vector<std::string> TelemetryColumns();

/// Writes the CSV: an identity (non-copyable; owns the file).
class TelemetryWriter {
 public:
  /// Creates (truncates) `path` and writes the header. Throws std::runtime_error with the path
  /// when the file cannot be written.
  /// `controller_columns` are appended after TelemetryColumns() (Controller::TelemetryColumnNames).
  explicit TelemetryWriter(const std::filesystem::path& path,
                           const std::vector<std::string>& controller_columns = {});
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// Appends one row. Every pointer of `frame` must be set.
  void Write(const TelemetryFrame& frame);
  /// Flushes to disk; throws std::runtime_error with the path if writing failed.
  void Flush();
  int rows() const { return rows_; }
  int columns() const { return columns_; }

 private:
  void Put(double value);       // kDigits significant digits
  void PutTime(double time_s);  // microseconds, fixed point

  std::filesystem::path path_;
  std::ofstream out_;
  std::string line_;
  int rows_ = 0;
  int columns_ = 0;
  int controller_columns_ = 0;
};

}  // namespace surefoot::sim
