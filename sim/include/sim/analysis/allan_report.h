#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/analysis/allan.h"
#include "sim/io/imu_csv.h"
#include "tracker/imu_sample.h"

/// The Allan analysis of a recording's six inertial axes, and its files (allan.csv,
/// allan_fit.json): what `armsim allan` writes.
namespace armsim::sim {

/// One analysed axis.
struct AllanAxis {
  std::string name;  ///< "gyr_x" … "acc_z"
  std::string unit;  ///< unit of the signal and of σ: "radps" or "mps2" (as in column names)
  AllanCurve curve;
  AllanFit fit;
};

/// The analysis of one recording: what allan.csv, allan_fit.json and the plot are made from.
struct AllanResult {
  std::string input_path;
  std::size_t n_samples = 0;
  double duration_s = 0.0;
  double rate_hz = 0.0;
  bool rate_from_option = false;  ///< --rate given (else the median time step)
  int points_per_decade = 10;
  std::vector<AllanAxis> axes;        ///< gyr_x, gyr_y, gyr_z, acc_x, acc_y, acc_z, same τ
  std::vector<std::string> notes;     ///< e.g. irregular sampling
  std::vector<std::string> warnings;  ///< AnalyseImuAllanFile: gaps, one line each
};

/// Pure part of the command: the Allan curves and fits of the six axes of `samples`.
/// `samples` must hold ≥ 3 samples and rate_hz be finite and > 0 (std::invalid_argument).
AllanResult AnalyseImuAllan(const std::vector<tracker::ImuSample>& samples, double rate_hz,
                            int points_per_decade = 10);

/// allan.csv: `tau_s`, then σ per axis with its unit in the name (gyr_x_radps, …, acc_z_mps2).
std::string AllanCsv(const AllanResult& result);
/// allan_fit.json: the record, and per axis N, B, τ_B, K (units in the key names) and the fit's
/// message. Non-finite values are written as null.
std::string AllanFitJson(const AllanResult& result);

/// Progress of AnalyseImuAllanFile: `rows` read so far while reading (axis empty), then each
/// axis as its curve is computed ("gyr_x", ...).
using AllanProgress = std::function<void(std::size_t rows, const std::string& axis)>;

/// Reads an IMU CSV (sim/io/imu_csv.h; magnetometer optional), checks its units and length (≥ 10
/// samples) and analyses it at `rate_hz` (empty: 1 / the median time step), with notes on a rate
/// that differs from the file's, on irregular sampling and on gaps (also in `warnings`, one line
/// each, for the command to print). Throws InputError (one line naming file and line).
///
/// The input is read once, as a stream (a file, a pipe): the six axes are spooled to anonymous
/// temporary files (no name; gone when the command ends) and analysed one at a time, so memory
/// is about 8 bytes per row (one axis) whatever the length, not 80 (every sample).
/// `format`: --time-unit and --columns.
AllanResult AnalyseImuAllanFile(const std::string& csv_path, std::optional<double> rate_hz,
                                int points_per_decade, const AllanProgress& progress = {},
                                const RecordingFormat& format = {});

}  // namespace armsim::sim
