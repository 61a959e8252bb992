#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/allan.h"
#include "tracker/imu_sample.h"

/// `armsim allan IMU.csv [-o DIR] [--rate HZ]`: overlapping Allan deviation of the six inertial
/// axes of a recording, with the IEEE Std 952 noise coefficients read off each curve.
namespace armsim::apps {

/// The command line of `armsim allan`, filled in by CLI11 during parsing.
struct AllanCliState {
  std::string csv_path;           ///< IMU CSV (ReadImuCsv's formats)
  std::string out_dir;            ///< empty: <folder of the CSV>/<stem>_allan
  std::optional<double> rate_hz;  ///< Hz; empty: 1 / median time step of the CSV
  int points_per_decade = 10;     ///< τ points per decade, 1 … 100
  CLI::App* command = nullptr;    ///< set by AddAllanCommand; dispatch when `*command` is true
};

/// Registers the `allan` subcommand on `app`, writing into `state` (which must outlive parsing).
void AddAllanCommand(CLI::App& app, AllanCliState& state);

/// Runs the command. Returns the exit status: 0 written, 2 bad input (one line on stderr naming
/// file and line), 3 an output could not be written. Prints a summary table on stdout.
int RunAllan(const AllanCliState& state);

/// One analysed axis.
struct AllanAxis {
  std::string name;  ///< "gyr_x" … "acc_z"
  std::string unit;  ///< unit of the signal and of σ: "radps" or "mps2" (as in column names)
  sim::AllanCurve curve;
  sim::AllanFit fit;
};

/// The analysis of one recording: what allan.csv, allan_fit.json and the plot are made from.
struct AllanResult {
  std::string input_path;
  std::size_t n_samples = 0;
  double duration_s = 0.0;
  double rate_hz = 0.0;
  bool rate_from_option = false;  ///< --rate given (else the median time step)
  int points_per_decade = 10;
  std::vector<AllanAxis> axes;     ///< gyr_x, gyr_y, gyr_z, acc_x, acc_y, acc_z, same τ
  std::vector<std::string> notes;  ///< e.g. irregular sampling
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

}  // namespace armsim::apps
