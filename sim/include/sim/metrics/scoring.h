#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sim/io/json.h"
#include "sim/motion/playback.h"
#include "tracker/arm_pipeline.h"

/// Truth against estimate: the numbers every run reports (definitions in docs/metrics.md).
namespace armsim::sim {

/// Per-axis statistics of a signed error series, in cm: mean of |e|, standard deviation of e
/// (population), root mean square of e — the three columns of the paper's Table 2.
struct AxisStats {
  double mean_abs_cm = 0.0, std_cm = 0.0, rms_cm = 0.0;
};
AxisStats AxisStatsOf(const std::vector<double>& error_cm);

/// AxisStats gathered one error at a time: sums for the mean of |e| and the RMS, Welford's
/// running mean and sum of squared deviations for the standard deviation.
class AxisAccumulator {
 public:
  void Add(double error_cm);
  AxisStats Stats() const;

 private:
  std::size_t n_ = 0;
  double sum_abs_ = 0.0, sum_sq_ = 0.0, mean_ = 0.0, m2_ = 0.0;
};

/// Least-squares slope of y over t, gathered one point at a time.
class SlopeAccumulator {
 public:
  void Add(double t_s, double y);
  double PerMinute() const;  ///< 0 for fewer than two points

 private:
  std::size_t n_ = 0;
  double st_ = 0.0, sy_ = 0.0, stt_ = 0.0, sty_ = 0.0;
};

/// Score's statistics gathered a pair at a time, so a run never holds its pairs to score them.
class ScoreAccumulator {
 public:
  explicit ScoreAccumulator(double warmup_s) : warmup_s_(warmup_s) {}
  /// One estimate and the truth at its time (else std::invalid_argument); left out when
  /// t < warmup_s.
  void Add(const TruthSample& truth, const tracker::ArmEstimate& est);
  /// The `orientation`, `position`, `angles` and `samples` blocks of metrics.json.
  Json Result() const;

 private:
  struct Angle {
    double sum_total = 0.0, sum_heading = 0.0, sum_inclination = 0.0, max = 0.0;
    SlopeAccumulator drift;
  };
  struct Position {
    AxisAccumulator axis[3];
    double sum_sq = 0.0, max = 0.0;
    SlopeAccumulator drift;
  };
  double warmup_s_;
  std::size_t total_ = 0, scored_ = 0;
  Angle upper_, fore_;
  /// the joint's relative orientation q_rel = q_upper⁻¹·q_fore, estimated against true: the
  /// figure two-segment chain papers report (it needs no common heading between the segments)
  double sum_rel_sq_ = 0.0, sum_rel_abs_ = 0.0, max_rel_ = 0.0;
  Position elbow_, wrist_;
  double sum_flexion_ = 0.0, sum_pronation_ = 0.0, sum_carrying_ = 0.0;
};

/// Scores estimates against truth sample by sample (same length and timestamps, else throws
/// std::invalid_argument); samples with t < warmup_s are left out. Returns the `orientation`,
/// `position`, `angles` and `samples` blocks of metrics.json (a ScoreAccumulator's Result).
Json Score(const std::vector<TruthSample>& truth, const std::vector<tracker::ArmEstimate>& est,
           double warmup_s);

}  // namespace armsim::sim
