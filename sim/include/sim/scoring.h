#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/playback.h"
#include "tracker/arm_pipeline.h"

/// Truth against estimate: the numbers every run reports (definitions in docs/metrics.md).
namespace armsim::sim {

using Json = nlohmann::ordered_json;

/// Per-axis statistics of a signed error series, in cm: mean of |e|, standard deviation of e
/// (population), root mean square of e — the three columns of the paper's Table 2.
struct AxisStats {
  double mean_abs_cm = 0.0, std_cm = 0.0, rms_cm = 0.0;
};
AxisStats AxisStatsOf(const std::vector<double>& error_cm);

/// Scores estimates against truth sample by sample (same length and timestamps, else throws
/// std::invalid_argument); samples with t < warmup_s are left out. Returns the `orientation`,
/// `position`, `angles` and `samples` blocks of metrics.json.
Json Score(const std::vector<TruthSample>& truth, const std::vector<tracker::ArmEstimate>& est,
           double warmup_s);

/// Every numeric dotted path a run's metrics.json holds (what `expect:` may name).
const std::vector<std::string>& MetricPaths();
bool IsKnownMetric(const std::string& dotted);

/// Looks a dotted path up in a metrics object; nullptr when absent or not a number.
const Json* FindMetric(const Json& metrics, const std::string& dotted);

}  // namespace armsim::sim
