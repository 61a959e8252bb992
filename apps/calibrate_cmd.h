#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

/// `armsim calibrate IMU.csv [--solver …] -o cal.json`: fits the accelerometer error model (the
/// paper's eqs. 3–6) to the static intervals of a recording — ours or a user's — with the same
/// detector and solvers as a scenario's `calibration:` block (docs/calibration.md).
namespace armsim::apps {

struct CalibrateCliState {
  CLI::App* command = nullptr;
  std::string csv_path;
  std::string out_path;  ///< default: <csv stem>_cal.json beside the CSV
  std::string solver = "lm";
  std::string objective;         ///< empty: the solver's default
  std::string parameterisation;  ///< empty: the solver's default
  int folds = 5;
  std::vector<std::string> sensors;          ///< --sensor; empty: all the recording has
  std::string gyro_bias = "adjacent_holds";  ///< --gyro-bias
  int bootstrap = 200;  ///< --bootstrap: resamples for the parameters' σ (0: none)
  /// the detector: a window and shortest pose that suit holds of 2 s and more; the noise measured
  /// on the first init_s seconds unless --acc-noise gives it
  double window_s = 0.5, threshold_factor = 2.0, min_interval_s = 0.5, init_s = 1.0;
  std::string acc_noise = "rest";  ///< --acc-noise: "rest" or σ in m/s²
  std::uint64_t seed = 1;
  std::string time_unit = "s";  ///< --time-unit
  std::string columns;          ///< --columns
};

void AddCalibrateCommand(CLI::App& app, CalibrateCliState& state);
/// Exit status: 0 a calibration was fitted and written, 1 the solver diverged (nothing written),
/// 2 bad input (the recording's poses too few or too similar to determine a calibration among it:
/// nothing written), 3 the output could not be written.
int RunCalibrate(const CalibrateCliState& state);

}  // namespace armsim::apps
