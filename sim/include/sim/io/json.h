#pragma once

#include <nlohmann/json.hpp>

namespace armsim::sim {

/// The JSON of every output (metrics.json, score and calibration files): keys keep the order
/// they were written in, so files diff cleanly.
using Json = nlohmann::ordered_json;

}  // namespace armsim::sim
