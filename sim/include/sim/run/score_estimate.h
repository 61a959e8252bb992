#pragma once

#include <cstddef>
#include <string>

#include "sim/io/json.h"

/// `armsim score RUN_DIR EST.csv`: an estimate made anywhere (the external-tracker protocol's
/// columns, sim/external/estimate_csv.h) scored against a run folder's truth exactly as the run
/// scored its own tracker, written as a folder that `armsim render --compare` and `armsim plot`
/// read like a run folder.
namespace armsim::sim {

struct ScoreEstimateOptions {
  std::string run_dir;        ///< a run folder (metrics.json, timeseries.csv)
  std::string estimate_path;  ///< the estimate CSV
  std::string out_dir;        ///< written: score.json, metrics.json, timeseries.csv
  std::string name;           ///< the estimate's label (default: the CSV's file stem)
};

struct ScoreEstimateResult {
  Json score;  ///< score.json: the orientation, position, angles and samples blocks
  std::size_t rows = 0;
};

/// Each estimate row is paired with the truth row of its time (within a quarter of the upper-arm
/// period); truth rows without an estimate are left out. Positions, when the CSV has none, by the
/// trackers' forward kinematics with the lengths the run's tracker was given. Throws InputError
/// naming the file and line (a missing file, a malformed row, a time with no truth), OutputError
/// when the folder cannot be written.
ScoreEstimateResult ScoreEstimate(const ScoreEstimateOptions& options);

}  // namespace armsim::sim
