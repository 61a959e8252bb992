#pragma once

#include <string>
#include <vector>

#include "sim/io/json.h"

/// Every number metrics.json can hold, by its dotted path: what `expect:` entries, seed studies
/// and sweeps may name (docs/metrics.md).
namespace armsim::sim {

/// Every numeric dotted path a run's metrics.json holds (what `expect:` may name).
const std::vector<std::string>& MetricPaths();
bool IsKnownMetric(const std::string& dotted);

/// Looks a dotted path up in a metrics object; nullptr when absent or not a number.
const Json* FindMetric(const Json& metrics, const std::string& dotted);

}  // namespace armsim::sim
