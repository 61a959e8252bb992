#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "sim/io/json.h"
#include "tracker/accel_calibration.h"
#include "tracker/imu_sample.h"

/// The calibration file `armsim calibrate` writes and `armsim track --calibration`, `armsim track
/// --calibration-upper/--calibration-fore` and a scenario's `imu.<which>.calibration_file` read:
/// one JSON for the three sensors of one IMU (docs/calibration.md, "The calibration file"). Version
/// 2 carries `format: "armsim-calibration"`, `version`, `units` and `model`; the accelerometer's K
/// and b_g at the top level (as version 1, which had nothing else and is still read), and optional
/// `gyro` and `mag` blocks, each applied when its status says it was fitted.
namespace armsim::sim {

inline constexpr const char* kCalibrationFormat = "armsim-calibration";
inline constexpr int kCalibrationVersion = 2;

/// ω = T·(ω_m − b), rad/s.
struct GyroCorrection {
  Eigen::Vector3d bias_radps = Eigen::Vector3d::Zero();
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
};

/// m = |B|·R_A_M·C·(m_m/|B| − b), in the recording's own unit (|B|: its mean field magnitude).
struct MagCorrection {
  tracker::AccelCalibration fit;  ///< C, b (and K) of the normalised field, as the accelerometer's
  double norm = 1.0;              ///< |B|, the recording's unit
  Eigen::Matrix3d R_A_M = Eigen::Matrix3d::Identity();  ///< into the accelerometer's frame
};

struct CalibrationFile {
  int version = 1;
  tracker::AccelCalibration accel;  ///< a = g·C·(a_m/g − b), in g
  std::optional<GyroCorrection> gyro;
  std::optional<MagCorrection> mag;
  /// Every correction the file holds, in place: accelerometer, then gyro and magnetometer where
  /// present (a field of (0, 0, 0), a recording without a magnetometer, is left as it is; NaN
  /// stays NaN). g: the gravity the accelerometer's fit is in units of.
  void Correct(tracker::ImuSample& s, double gravity_mps2 = 9.80665) const;
  std::string Describe() const;  ///< "accelerometer, gyroscope and magnetometer" etc.
};

/// Reads a calibration file (version 1: K and b_g only; version 2: the blocks above). Throws
/// std::runtime_error with one line: "PATH: cannot open: REASON", or "PATH: not a calibration
/// (...): WHAT" for a file that does not parse, lacks a key, holds a version this build does not
/// know, or whose matrices are not finite and invertible.
CalibrationFile LoadCalibrationFile(const std::string& path);

/// Adds the file's header keys (format, version, units, model) to `armsim calibrate`'s JSON.
void AddCalibrationFileHeader(Json& j);

}  // namespace armsim::sim
