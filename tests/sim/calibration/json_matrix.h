#pragma once

#include <Eigen/Core>

#include "sim/io/json.h"

namespace armsim::sim::testing {

/// A 3×3 matrix written row by row in a calibration JSON ([[m00, m01, m02], ...]).
inline Eigen::Matrix3d MatrixOf(const Json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j.at(r).at(c).get<double>();
  return m;
}

}  // namespace armsim::sim::testing
