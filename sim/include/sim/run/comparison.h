#pragma once

#include <vector>

#include "sim/scenario/scenario.h"

namespace armsim::sim {

/// The built-in comparison (`armsim run --compare` on a scenario without a `compare:` list):
/// the scenario's own tracker, the library's named variants (tracker/variants.h) with this
/// setup's lengths, alignment and calibration, and the library's ablations of the scenario's
/// tracker (tracker::Ablations; none when it is an external program), then "no calibration"
/// where the scenario calibrates.
std::vector<ComparisonEntry> DefaultComparison(const TrackerConfig& base);

}  // namespace armsim::sim
