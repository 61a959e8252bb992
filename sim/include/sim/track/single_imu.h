#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/calibration/calibration_file.h"
#include "sim/io/imu_csv.h"
#include "sim/io/recording_checks.h"
#include "tracker/accel_calibration.h"
#include "tracker/quat_filter.h"
#include "tracker/quat_smoother.h"

/// One IMU's recording through an attitude filter of the tracker library, written as
/// `t_s,qw,qx,qy,qz,flags` and optionally scored against an orientation reference with BROAD's
/// metric (Laidig et al. 2021): what `armsim track --imu` does (docs/track.md).
namespace armsim::sim {

/// An orientation reference (sensor → ENU per row, `movement` marking the scored rows).
struct OrientationReference {
  std::string path;
  ReferenceCsv csv;
  std::vector<Eigen::Quaterniond> q;  ///< normalised; NaN where the row has none
  std::size_t movement = 0;           ///< rows with movement = 1
  std::size_t scorable = 0;           ///< … and a usable quaternion
};

/// Reads a reference CSV; throws InputError (naming file and line) for a bad one or one with no
/// scorable row.
OrientationReference LoadOrientationReference(const std::string& path);

/// BROAD's RMSEs over the scored rows.
struct BroadScore {
  std::size_t scored = 0, no_estimate = 0;
  double sum_total = 0.0, sum_heading = 0.0, sum_inclination = 0.0;  ///< rad²
  /// RMSE in degrees of one sum; NaN when nothing was scored.
  double Rmse(double sum_rad2) const;
};

/// The filters `armsim track --imu` runs: "quat" (QuatFilter, the default), "euler" (EulerKf),
/// "euler_paper" (EulerKf with the paper's heading and first-order integration).
const std::vector<std::string>& SingleImuFilterNames();

struct SingleImuOptions {
  std::string imu_path;         ///< the recording (sim/io/imu_csv.h columns, mag required)
  std::string out_path;         ///< OUT.csv, written atomically
  std::string filter = "quat";  ///< one of SingleImuFilterNames()
  bool enu = true;              ///< output world frame ENU (else NED)
  const OrientationReference* reference = nullptr;  ///< scored against when given
  const CalibrationFile* calibration = nullptr;     ///< applied before the filter
  RecordingFormat format;                           ///< --time-unit, --columns
  /// filter "quat": its parameters (armsim track sets gyro_samples from --gyro-samples)
  tracker::QuatFilterParams quat;
  /// filter "quat": smooth the whole recording (tracker/quat_smoother.h) before writing: every
  /// estimate uses the later samples too. Holds ≈ 0.7 KB per row until the end.
  bool offline = false;
  /// offline: what the output keeps of the smoothed heading (tracker/quat_smoother.h)
  tracker::OfflineHeading offline_heading = tracker::OfflineHeading::kForward;
  /// called every 10^6 rows with the rows tracked so far and the seconds taken
  std::function<void(std::size_t rows, double seconds)> progress;
};

struct SingleImuResult {
  std::size_t rows = 0;
  double t_first_s = 0.0, t_last_s = 0.0;
  double median_step_s = 0.0;  ///< of the whole recording
  GapStats gaps;
  FaultStats faults;
  ImuCsvReport report;
  BroadScore score;
  std::size_t bytes = 0;  ///< of OUT.csv
  /// filter "quat": the magnetometer's lag behind the gyro at the end, estimated or fixed (s),
  /// and its posterior σ (0 when fixed); NaN for the other filters
  double mag_delay_s = std::numeric_limits<double>::quiet_NaN();
  double mag_delay_sd_s = std::numeric_limits<double>::quiet_NaN();
  /// The recording's warnings (NaN/Inf rows, gaps, faulty rows), one line each.
  std::vector<std::string> Warnings(const std::string& path) const;
};

/// Tracks the recording in one streamed pass (no recording is held in memory, unless offline):
/// rows are parsed, checked, calibrated, filtered, scored and formatted a block at a time. Gaps
/// need the whole recording's median step: when the first block's estimate of it misjudged a step,
/// the pass is run again with the true median. Throws InputError for bad input (nothing is then
/// written) and OutputError when OUT.csv cannot be written.
SingleImuResult TrackSingleImu(const SingleImuOptions& options);

/// The score file of a scored run (`--score-json`): inputs, metric, counts, RMSEs.
nlohmann::json SingleImuScoreJson(const SingleImuOptions& options, const SingleImuResult& result,
                                  const std::string& calibration_path);

}  // namespace armsim::sim
