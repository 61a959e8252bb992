#pragma once

// Internal to armsim::sim: the scenario file's blocks, one reader each (motion_block.cc,
// imu_block.cc, tracker_block.cc, calibration_block.cc), called by LoadScenario (scenario.cc).
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "scenario/yaml_reader.h"
#include "sim/io/one_line.h"
#include "sim/scenario/scenario.h"
#include "tracker/param_error.h"
#include "tracker/rotation.h"

namespace armsim::sim::scenario_blocks {

using yaml_reader::Context;
using yaml_reader::Exists;
using yaml_reader::IsDirectory;
using yaml_reader::IsFile;
using yaml_reader::Join;
using yaml_reader::MapReader;

using tracker::kDegPerRad;
using tracker::kRadPerDeg;

/// A number as a message shows it: 6 significant digits.
inline std::string Num(double v) { return FormatNumber(v, "%g"); }

/// A field of a validated struct whose scenario key differs from its name: the key, the factor
/// from the field's unit to the key's, and the key's unit for the quoted value.
struct KeyFor {
  const char* field;
  const char* key;
  double scale = 1.0;
  const char* unit = "";
};

/// A ParamError as a ScenarioError at `r`'s key for the error's field: the field's own name
/// (nested fields by their last part), or the key `keys` gives it.
[[noreturn]] void FailAt(MapReader& r, const tracker::ParamError& e,
                         std::initializer_list<KeyFor> keys);

/// Runs a `…::Validate()` and reports its ParamError at the block's key (FailAt).
template <class Fn>
void ValidateAt(MapReader& r, Fn&& validate, std::initializer_list<KeyFor> keys = {}) {
  try {
    validate();
  } catch (const tracker::ParamError& e) {
    FailAt(r, e, keys);
  }
}

/// `motion:` (required): its kind's keys and the calibration posture.
void ReadMotion(const Context& ctx, const YAML::Node& root, MapReader& top, Scenario& sc);
/// `imu.upper:` / `imu.fore:`: rate, placement, the error models, calibration, soft tissue.
void ReadImu(MapReader& r, ImuConfig& imu);
/// `tracker:` (and each `compare:` entry's): the named variant and the keys that override it.
void ReadTracker(MapReader& r, TrackerConfig& t);
/// `calibration:`: the scenario's own accelerometer fit.
void ReadCalibration(MapReader& r, CalibrationConfig& c);
/// `expect:`: bounds on metrics.
void ReadExpect(const Context& ctx, const YAML::Node& list, std::vector<Expectation>& out);

}  // namespace armsim::sim::scenario_blocks
