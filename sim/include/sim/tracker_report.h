#pragma once

#include <string>
#include <vector>

#include "sim/playback.h"
#include "sim/scenario.h"
#include "sim/scoring.h"
#include "tracker/arm_pipeline.h"

/// What a tracker run reports beyond the error metrics of sim/scoring.h: its configuration, the
/// constraint, alignment and filter blocks of metrics.json, the magnetic-disturbance recovery and
/// the rows of the built-in comparison (docs/metrics.md).
namespace armsim::sim {

/// The `tracker` block: variant, filter, constraint mode, alignment, integration.
Json TrackerBlock(const TrackerConfig& config);

/// The `constraints`, `alignment`, `filter` and (when an IMU's field is disturbed) `magnetic`
/// blocks. `truth` pairs with track.estimates one to one; samples before warmup_s are left out of
/// the statistics. true_upper_sensor / true_fore_sensor: the injected mountings, segment ← sensor.
Json TrackBlocks(const Scenario& scenario, const tracker::ArmTrack& track,
                 const std::vector<TruthSample>& truth, double warmup_s,
                 const Eigen::Quaterniond& true_upper_sensor,
                 const Eigen::Quaterniond& true_fore_sensor);

/// One row of `comparison`: the variant's name, tracker block and headline metrics.
Json ComparisonRow(const ComparisonEntry& entry, const tracker::ArmTrack& track,
                   const std::vector<TruthSample>& truth, double warmup_s);

/// comparison.md: the rows as a Markdown table.
std::string ComparisonMarkdown(const std::string& scenario_name, const Json& rows);

/// Every numeric path TrackBlocks can write (for `expect:`).
const std::vector<std::string>& TrackMetricPaths();

}  // namespace armsim::sim
