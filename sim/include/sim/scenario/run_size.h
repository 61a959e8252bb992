#pragma once

#include <string>

#include "sim/scenario/scenario.h"

/// What a scenario's run will need, computed from the scenario alone before anything is built or
/// allocated, and the limits a run is held to: `armsim validate` refuses a scenario over them
/// with the key that makes it so, and a run checks them before it starts (docs/scenarios.md,
/// "Run size").
namespace armsim::sim {

struct RunSize {
  double simulated_s = 0.0;   ///< the motion with its calibration posture
  double steps = 0.0;         ///< internal (kinematic) steps played
  double samples = 0.0;       ///< IMU samples, both units
  double output_bytes = 0.0;  ///< imu_*.csv and timeseries.csv, typical number widths
  double memory_bytes = 0.0;  ///< the largest holdings: IK knots, waypoints, decimators, and
                              ///< the whole recording where a calibration fit needs it
  /// the key that contributes most to memory_bytes ("motion", "imu.upper.rate_hz", ...)
  std::string memory_key;
};

struct RunLimits {
  double max_duration_s = 4.0 * 3600.0;                ///< --max-duration: simulated seconds
  double max_memory_bytes = 4.0 * 1024 * 1024 * 1024;  ///< --max-memory (given in MB)
};

RunSize EstimateRunSize(const Scenario& sc);

/// Throws ScenarioError at the scenario's motion block (duration) or the key that dominates the
/// memory when the run would exceed `limits`; says how much it would need and which option
/// raises the limit.
void CheckRunSize(const Scenario& sc, const RunLimits& limits = {});

/// "12.3 MB", "1.5 GB": a byte count for messages.
std::string FormatBytes(double bytes);

}  // namespace armsim::sim
