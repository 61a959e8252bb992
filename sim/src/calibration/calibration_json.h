#pragma once

#include <Eigen/Core>

#include "sim/io/json.h"
#include "tracker/accel_calibration.h"

// The pieces the calibration blocks of the JSON share (calibration_run.cc, gyro_calibration.cc,
// mag_calibration.cc): internal to sim/src/calibration.
namespace armsim::sim::calibration_json {

/// A fit that gave parameters: converged, or stopped at a cap or a stall with its best point.
inline bool IsResult(tracker::CalibStatus s) {
  return s == tracker::CalibStatus::kConverged || s == tracker::CalibStatus::kIterationCap ||
         s == tracker::CalibStatus::kStalled;
}

inline Json VectorJson(const Eigen::Vector3d& v) { return Json{v.x(), v.y(), v.z()}; }

/// Row by row: [[m00, m01, m02], ...].
inline Json MatrixJson(const Eigen::Matrix3d& m) {
  Json rows = Json::array();
  for (int i = 0; i < 3; ++i) rows.push_back(Json{m(i, 0), m(i, 1), m(i, 2)});
  return rows;
}

}  // namespace armsim::sim::calibration_json
