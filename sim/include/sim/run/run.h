#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/io/output_folder.h"
#include "sim/metrics/scoring.h"
#include "sim/motion/playback.h"
#include "sim/scenario/run_size.h"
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
  /// the series were staged in this folder as the run went (RunOptions::out)
  std::string streamed_to;
  Json metrics;  ///< the whole metrics.json
  /// with RunOptions::variant_metrics: per `compare:` entry, the whole metrics object as that
  /// tracker would have written it as the scenario's own (scenario-level blocks shared)
  std::vector<Json> variant_metrics;
  std::vector<std::string> failures;  ///< missed expectations, one line each
  /// what the run noticed that may spoil it (a part saturated by the motion), one line each;
  /// also in metrics.json's `warnings`
  std::vector<std::string> warnings;
  std::size_t steps = 0;  ///< internal steps played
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
  /// A results folder that imu_upper.csv, imu_fore.csv and timeseries.csv are staged in as the
  /// run goes (sim/io/output_folder.h); WriteRunOutputs then stages comparison.md and
  /// metrics.json and publishes them all. A run that fails leaves the folder's previous run as
  /// it was. Null: nothing is written during the run.
  OutputFolder* out = nullptr;
  /// Keep the series in RunResult (upper, fore, truth, estimate). false: the run holds only a
  /// few samples of them at a time (the trackers, the scoring and the CSVs take them as they
  /// come), so its memory does not grow with its length — except in runs with a
  /// `calibration:` block, whose fit needs the whole recording.
  bool keep_series = true;
  /// checked before anything is built (CheckRunSize): a run over them throws ScenarioError
  RunLimits limits;
};

RunResult RunScenario(const Scenario& scenario, const RunOptions& options);

/// Runs a loaded scenario. `seed` replaces the scenario's seed when given. Bad input that only
/// shows when the motion is built (an unreachable wrist path) throws ScenarioError pointing at the
/// motion block; a model that does not load throws ScenarioError naming the model file.
RunResult RunScenario(const Scenario& scenario, std::optional<std::uint64_t> seed = std::nullopt);

/// Checks the run's size against `limits` (sim/scenario/run_size.h), builds everything a run
/// needs without playing it and finds each external tracker's program without starting it
/// (used by `armsim validate`). Throws like RunScenario.
void CheckScenarioRunnable(const Scenario& scenario, const RunLimits& limits = {});

/// Checks the scenario's `expect:` entries against metrics; one message per miss, e.g.
/// "position.wrist.rmse_3d_cm = 0.42 > max 0.3 (scenarios/x.yaml:30:5)".
std::vector<std::string> CheckExpectations(const std::vector<Expectation>& expect,
                                           const Json& metrics);

/// Stages metrics.json, timeseries.csv, imu_upper.csv, imu_fore.csv (unless the run staged them
/// in `folder` already) and comparison.md in `folder` and publishes it: the folder's previous
/// run is replaced whole, metrics.json last; `stale` names more files of the previous run to
/// remove (a video rendered from it). Throws OutputError naming the file on failure.
void WriteRunOutputs(const RunResult& run, OutputFolder& folder,
                     const std::vector<std::string>& stale = {});
/// The same into `dir`, created if missing and locked while it is written (FolderBusyError).
void WriteRunOutputs(const RunResult& run, const std::string& dir);

/// The IMU CSV header of `armsim track` and imu_*.csv.
extern const char* const kImuCsvHeader;
std::string ImuCsv(const std::vector<tracker::ImuSample>& samples);

}  // namespace armsim::sim
