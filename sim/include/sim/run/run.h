#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/metrics/scoring.h"
#include "sim/motion/playback.h"
#include "sim/scenario/scenario.h"
#include "tracker/arm_pipeline.h"

/// One scenario run end to end: model → motion → playback → sensor models → tracker → score →
/// expectations. The tracker sees only the measured IMU samples (with `tracker.calibrate`, those
/// samples corrected by the run's own `calibration:` fit to them;
/// sim/calibration/calibration_run.h).
namespace armsim::sim {

struct RunResult {
  Scenario scenario;
  std::uint64_t seed = 0;
  /// measured, as written to imu_*.csv; with RunOptions::keep_series false, empty
  std::vector<tracker::ImuSample> upper, fore;
  std::vector<TruthSample> truth;              ///< paired with estimate, one to one
  std::vector<tracker::ArmEstimate> estimate;  ///< the scenario's own tracker's
  /// the series were written to this folder as the run went (RunOptions::stream_dir)
  std::string streamed_to;
  Json metrics;  ///< the whole metrics.json
  /// with RunOptions::variant_metrics: per `compare:` entry, the whole metrics object as that
  /// tracker would have written it as the scenario's own (scenario-level blocks shared)
  std::vector<Json> variant_metrics;
  std::vector<std::string> failures;  ///< missed expectations, one line each
  std::size_t steps = 0;              ///< internal steps played
};

struct RunOptions {
  std::optional<std::uint64_t> seed;  ///< replaces the scenario's seed
  /// the compiled scenario.model, shared read-only between threads (sweeps compile it once); the
  /// run copies it (mj_copyModel) to place its IMU sites. Null: the run loads the model itself.
  const mjModel* model = nullptr;
  /// an mjData made for `model` (same sizes), reset and reused by the playback: a sweep worker's
  /// own. Null: the run makes one. Ignored without `model`.
  mjData* data = nullptr;
  /// also the full metrics of every compare: entry (RunResult::variant_metrics)
  bool variant_metrics = false;
  /// A folder (created if missing) that imu_upper.csv, imu_fore.csv and timeseries.csv are
  /// written into as the run goes, each atomically (a run that fails leaves none of them, and
  /// a metrics.json already there is removed first); WriteRunOutputs then adds comparison.md
  /// and metrics.json. Empty: nothing is written during the run.
  std::string stream_dir;
  /// Keep the series in RunResult (upper, fore, truth, estimate). false: the run holds only a
  /// few samples of them at a time (the trackers, the scoring and the CSVs take them as they
  /// come), so its memory does not grow with its length — except in runs with a
  /// `calibration:` block, whose fit needs the whole recording.
  bool keep_series = true;
};

RunResult RunScenario(const Scenario& scenario, const RunOptions& options);

/// Runs a loaded scenario. `seed` replaces the scenario's seed when given. Bad input that only
/// shows when the motion is built (an unreachable wrist path) throws ScenarioError pointing at the
/// motion block; a model that does not load throws ScenarioError naming the model file.
RunResult RunScenario(const Scenario& scenario, std::optional<std::uint64_t> seed = std::nullopt);

/// Builds everything a run needs without playing it (used by `armsim validate`). Throws like
/// RunScenario.
void CheckScenarioRunnable(const Scenario& scenario);

/// Checks the scenario's `expect:` entries against metrics; one message per miss, e.g.
/// "position.wrist.rmse_3d_cm = 0.42 > max 0.3 (scenarios/x.yaml:30:5)".
std::vector<std::string> CheckExpectations(const std::vector<Expectation>& expect,
                                           const Json& metrics);

/// Writes metrics.json, timeseries.csv, imu_upper.csv, imu_fore.csv (unless the run streamed
/// them to `dir` already) and comparison.md into `dir` (created if missing), each atomically,
/// metrics.json last. Throws OutputError naming the file on failure.
void WriteRunOutputs(const RunResult& run, const std::string& dir);

/// The IMU CSV header of `armsim track` and imu_*.csv.
extern const char* const kImuCsvHeader;
std::string ImuCsv(const std::vector<tracker::ImuSample>& samples);

}  // namespace armsim::sim
