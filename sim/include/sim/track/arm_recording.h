#pragma once

#include <string>
#include <vector>

#include "sim/io/imu_csv.h"
#include "tracker/arm_pipeline.h"
#include "tracker/imu_sample.h"

/// Two IMUs' recordings through the library's arm tracker, written as `arm.csv`: what
/// `armsim track --upper --fore` does (docs/track.md).
namespace armsim::sim {

/// One IMU's recording, checked and (optionally) calibrated.
struct ImuRecording {
  std::string path;
  std::vector<tracker::ImuSample> samples;
  ImuCsvReport report;
  std::vector<std::string> warnings;  ///< NaN/Inf rows, gaps, faulty rows: one line each
};

/// Reads and checks a recording (units, time order, NaN/Inf rows, gaps, faulty rows) and applies
/// the accelerometer calibration JSON at `calibration_path` (none when empty). Throws InputError.
ImuRecording LoadImuRecording(const std::string& path, const std::string& calibration_path,
                              const RecordingFormat& format = {});

/// The arm.csv header: joint positions (NED, m, from the shoulder), elbow angles (deg), segment
/// orientations (segment → NED, w ≥ 0).
extern const char* const kArmCsvHeader;
/// The same columns as names, and one estimate's values in their order (full precision: the CSV
/// rounds positions to 6 decimals, angles to 4, quaternions to 9).
const std::vector<std::string>& ArmColumns();
void AppendArmValues(const tracker::ArmEstimate& e, std::vector<double>& out);

/// Runs tracker::TrackArm on both recordings with `params` and writes `out_dir`/arm.csv (the
/// folder created when missing) atomically; returns its path. Throws InputError when the
/// tracker refuses the recordings, OutputError when the file cannot be written.
std::string TrackArmRecording(const ImuRecording& upper, const ImuRecording& fore,
                              const tracker::ArmTrackerParams& params, const std::string& out_dir);

}  // namespace armsim::sim
