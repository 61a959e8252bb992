#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sim/metrics/scoring.h"
#include "sim/motion/playback.h"
#include "sim/scenario/scenario.h"
#include "tracker/arm_pipeline.h"

/// What a tracker run reports beyond the error metrics of sim/metrics/scoring.h: its configuration,
/// the constraint, alignment and filter blocks of metrics.json, the magnetic-disturbance recovery
/// and the rows of the built-in comparison (docs/metrics.md).
namespace armsim::sim {

/// The `tracker` block: variant, filter, constraint mode, alignment, integration.
Json TrackerBlock(const TrackerConfig& config);

/// Everything one tracker's run reports, gathered an (estimate, truth) pair at a time, so a run
/// never holds its pairs to score them: Score's blocks (sim/metrics/scoring.h), the `constraints`,
/// `alignment`, `filter` and (when an IMU's field is disturbed) `magnetic` blocks, and its row of
/// `comparison`. Pairs before warmup_s are left out of the statistics (the magnetic block, which
/// times the recovery from the disturbance, sees them all).
class TrackScorer {
 public:
  TrackScorer(const Scenario& scenario, double warmup_s);
  /// One estimate and the truth at its time, in time order.
  void Add(const TruthSample& truth, const tracker::ArmEstimate& est);
  /// Score's blocks and the stage blocks. `track`: the tracker's summary (counters, mountings,
  /// filter reports; its estimates are not read). true_upper_sensor / true_fore_sensor: the
  /// injected mountings, segment ← sensor.
  Json Blocks(const tracker::ArmTrack& track, const Eigen::Quaterniond& true_upper_sensor,
              const Eigen::Quaterniond& true_fore_sensor) const;
  /// The `comparison` row: the variant's name, tracker block and headline metrics.
  Json Row(const ComparisonEntry& entry, const tracker::ArmTrack& track) const;

 private:
  struct Constraints {
    std::size_t scored = 0, infeasible_before = 0, infeasible_after = 0, held = 0;
    double sum_before = 0.0, max_before = 0.0, sum_after = 0.0, max_after = 0.0;  // deg², deg
  };
  struct Magnetic {  // one IMU's recovery after its last disturbance ends
    bool on = false;
    std::vector<std::pair<double, double>> windows_s;  // the disturbances, start and end
    double end_s = 0.0, during_deg = 0.0, sum_after = 0.0, recovered_at_s = 0.0, last_t_s = 0.0;
    bool recovered = false, any = false;
    std::size_t flagged = 0, after = 0;
  };
  Json ConstraintsBlock(const tracker::ArmTrack& track) const;
  static Json MagneticBlock(const Magnetic& m);

  double warmup_s_;
  ScoreAccumulator score_;
  Constraints constraints_;
  Magnetic magnetic_[2];  // upper, fore
};

/// comparison.md: the rows as a Markdown table.
std::string ComparisonMarkdown(const std::string& scenario_name, const Json& rows);

}  // namespace armsim::sim
