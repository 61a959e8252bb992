#pragma once

#include <string>
#include <vector>

#include "sim/motion/playback.h"
#include "tracker/arm_pipeline.h"
#include "tracker/imu_sample.h"

/// The columns of a run's tables as numbers: what imu_*.csv and timeseries.csv hold, one place
/// for their names and values (the CSV writers format these; the Python module hands them over
/// as arrays). Units are in the names (docs/metrics.md).
namespace armsim::sim {

/// imu_*.csv's columns: t_s, gyro (rad/s), accelerometer (m/s²), magnetometer (µT).
const std::vector<std::string>& ImuColumns();
/// One sample's values in ImuColumns() order, appended to `out`.
void AppendImuValues(const tracker::ImuSample& x, std::vector<double>& out);

/// timeseries.csv's columns: time; truth and estimate (segment quaternions w,x,y,z, elbow and
/// wrist positions, elbow angles in degrees); the errors; every model joint's true angle.
const std::vector<std::string>& TimeseriesColumns();
/// One truth/estimate pair's values in TimeseriesColumns() order, appended to `out`.
void AppendTimeseriesValues(const TruthSample& t, const tracker::ArmEstimate& e,
                            std::vector<double>& out);

}  // namespace armsim::sim
